#pragma once
// Numbers as people write them in messages: "582", "0.5", "256", "-12.25" (at most `decimals`
// places, no trailing zeros), never "256.000000".
#include <string>

namespace sabci {

std::string decimal(double v, int decimals = 3);

}  // namespace sabci
