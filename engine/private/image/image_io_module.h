// The interface between the engine (image_data.cpp) and the OpenImageIO module
// (image_io_oiio.cpp, built as build/lib/libwrinkle-oiio.so and dlopen'ed on first use).
// Internal: not part of the engine's API.
//
// Plain extern "C" names, so dlsym finds them unmangled. Both sides are built from the same tree
// by the same compiler, so the arguments may be C++ objects (ImageData, std::string); the
// version function guards against a stale module from another build.
#pragma once

#include <cstddef>
#include <string>

#include "image/image_data.h"

#define WRINKLE_OIIO_MODULE_NAME "libwrinkle-oiio.so"

// Bump whenever a signature below or the layout of ImageData changes.
#define WRINKLE_OIIO_ABI_VERSION 2

extern "C" {

/// WRINKLE_OIIO_ABI_VERSION * 1000003 + sizeof(ImageData) + 7 * sizeof(ImageComparison), as the
/// module was built.
using WrinkleOiioAbiFn = std::size_t();

/// Reads `name` (a file, or with `bytes` non-null the `size` encoded bytes; `name` then picks the
/// reader by its extension). On failure returns false with the message in *error, without the
/// leading "<name>: " (the engine adds its own name for the image).
using WrinkleOiioReadFn = bool(const char* name, const void* bytes, std::size_t size,
                               int unassociatedAlpha, wrinkle::ImageData* out, std::string* error);

/// Writes `image` to `tempPath` with the writer OIIO picks for `realName`. Checked by the engine
/// before: sizes, formats, folder. Errors as for reading.
using WrinkleOiioWriteFn = bool(const char* realName, const char* tempPath,
                                const wrinkle::ImageData* image, std::string* error);

/// ImageBufAlgo::compare of two images of one layout (checked by the engine); with `diff`, also
/// |a - b| of the first three channels times `diffGain`, as RGB8.
using WrinkleOiioCompareFn = bool(const wrinkle::ImageData* a, const wrinkle::ImageData* b,
                                  double failThreshold, wrinkle::ImageData* diff, float diffGain,
                                  wrinkle::ImageComparison* out, std::string* error);

WrinkleOiioAbiFn wrinkle_oiio_abi;
WrinkleOiioReadFn wrinkle_oiio_read;
WrinkleOiioWriteFn wrinkle_oiio_write;
WrinkleOiioCompareFn wrinkle_oiio_compare;
}

inline constexpr std::size_t kWrinkleOiioAbi =
    std::size_t{WRINKLE_OIIO_ABI_VERSION} * 1000003u + sizeof(wrinkle::ImageData) + 7 * sizeof(wrinkle::ImageComparison);
