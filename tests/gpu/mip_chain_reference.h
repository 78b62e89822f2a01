// writeMipChain as it was before its fast paths (mip_chain_reference.cpp), test-only.
#pragma once

#include <cstddef>
#include <span>

#include "gpu/texture.h"

namespace wrinkle::reference {

void referenceWriteMipChain(const ImageData& pixels, const TextureDesc& desc,
                            const MipChainLayout& layout, std::span<std::byte> out);

}  // namespace wrinkle::reference
