// Maps an invalid item of a .vmesh model to a byte offset, so that the reader's errors point at
// the record in the file while the writer's (which has no file yet) point at 0. Private.
#pragma once

#include <cstdint>
#include <functional>

#include "verve/formats/vmesh.h"

namespace verve::vmesh {

enum class Table { Node, Submesh, Material, Texture, Morph, MorphTarget, MorphData, Instance };
using Locator = std::function<std::uint64_t(Table, std::size_t index)>;

fmt::Result<void> validate(const Mesh& mesh, const Locator& at);

}  // namespace verve::vmesh
