// The one diagnostic format of every tool.
#include <catch2/catch.hpp>

#include <sstream>

#include "verve/diag/diagnostics.h"

using namespace verve;

TEST_CASE("diagnostics: printed with file, severity, code, location and message", "[diag]") {
    diag::Reporter r;
    r.error("BadTexIndex", "model.gltf", "/materials/2/normalTexture/index", "is 7, but the asset has 3 textures");
    r.warning("UNUSED_OBJECT", "model.gltf", "/images/0", "is not used");
    r.add(diag::from_format_error(
        fmt::make_error(fmt::ErrorCode::BadChecksum, 1184, "chunk VTXD does not match its checksum"), "model.vmesh"));
    std::ostringstream out;
    r.print(out);
    CHECK(out.str() ==
          "model.gltf: error[BadTexIndex]: /materials/2/normalTexture/index is 7, but the asset has 3 textures\n"
          "model.gltf: warning[UNUSED_OBJECT]: /images/0 is not used\n"
          "model.vmesh: error[BadChecksum]: byte 1184: chunk VTXD does not match its checksum\n");
    CHECK(r.count(diag::Severity::Error) == 2);
    CHECK(r.count(diag::Severity::Warning) == 1);
    CHECK(r.has_errors());
}

TEST_CASE("diagnostics: JSON pointer tokens are escaped", "[diag]") {
    CHECK(diag::pointer_token("a/b~c") == "a~1b~0c");
    CHECK(diag::pointer_token("plain") == "plain");
}
