#include "core/memory_budget.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace wrinkle {
namespace {

std::atomic<std::uint64_t> budget{0};

std::uint64_t physicalMemory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return std::uint64_t{4} << 30;  // unknown: a small machine's
  return std::uint64_t(pages) * std::uint64_t(size);
}

}  // namespace

std::uint64_t memoryBudget() {
  const std::uint64_t set = budget.load();
  return set ? set : physicalMemory() / 2;
}

void setMemoryBudget(std::uint64_t bytes) { budget.store(bytes); }

std::string describeBytes(std::uint64_t bytes) {
  static const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = double(bytes) / 1024;
  int u = 0;
  while (v >= 1024 && u < 5) v /= 1024, ++u;
  char text[32];
  std::snprintf(text, sizeof text, "%.*f %s", v < 10 ? 1 : 0, v, units[u]);
  return text;
}

Status checkMemoryClaim(const std::string& what, std::uint64_t bytes) {
  if (bytes <= memoryBudget()) return {};
  return Error{what + ": " + describeBytes(bytes) + " is more than the memory budget of " +
               describeBytes(memoryBudget()) + " (refused before allocating; --memory-budget raises it)"};
}

std::optional<std::uint64_t> parseByteSize(const std::string& text) {
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return std::nullopt;
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  std::string unit(end);
  if (!std::isfinite(number) || number <= 0) return std::nullopt;
  if (unit == "%") {
    if (number > 100) return std::nullopt;
    return std::uint64_t(double(physicalMemory()) * number / 100);
  }
  for (char& c : unit) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (unit.size() == 3 && unit[1] == 'i' && unit[2] == 'b') unit.erase(1, 1);  // "gib" -> "gb"
  static const struct { const char* name; int shift; } units[] = {
      {"", 0}, {"b", 0}, {"k", 10}, {"kb", 10}, {"m", 20}, {"mb", 20}, {"g", 30}, {"gb", 30}, {"t", 40}, {"tb", 40}};
  for (const auto& u : units) {
    if (unit != u.name) continue;
    const double bytes = number * std::ldexp(1.0, u.shift);
    if (bytes < 1 || bytes > std::ldexp(1.0, 62)) return std::nullopt;
    return std::uint64_t(bytes);
  }
  return std::nullopt;
}

}  // namespace wrinkle
