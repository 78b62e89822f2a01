const float kHelperRed = 0.75;
