// ltc_fit: the thin main over verve::ltc_fit (see verve/ltc_fit/tool.h).
#include <iostream>

#include "verve/ltc_fit/tool.h"

int main(int argc, char** argv) {
    return verve::ltc_fit::main_with_args(argc, argv, std::cout, std::cerr);
}
