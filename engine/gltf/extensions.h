// The glTF extensions wrinkle knows, in one table: which it implements, which it ignores (optional
// ones that change nothing wrinkle draws) and which it refuses by name with a reason. The loader
// (gltf/source.cpp) and `wrinkle info` both read it; an extension missing from the table is
// refused when required and ignored with a warning when only used.
#pragma once

#include <span>
#include <string_view>

namespace wrinkle::gltf {

enum class ExtensionSupport {
  Supported,  // implemented: required or used, it is honoured
  Ignored,    // optional and without effect on a wrinkle render: one warning line, then ignored
  Refused,    // known and not implemented: refused when required, ignored with a warning if used
};

struct ExtensionInfo {
  std::string_view name;
  ExtensionSupport support;
  std::string_view note;  // what wrinkle does with it, or why it cannot
};

/// Every extension in the table, in a stable order (supported, ignored, refused).
std::span<const ExtensionInfo> knownExtensions();

/// The table's entry for `name`; nullptr when wrinkle does not know it.
const ExtensionInfo* findExtension(std::string_view name);

/// "supported", "ignored" or "refused".
const char* extensionSupportName(ExtensionSupport support);

}  // namespace wrinkle::gltf
