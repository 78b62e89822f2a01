# The windowed viewer and the shader playground arrive with their own issue.
