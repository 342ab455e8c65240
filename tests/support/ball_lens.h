#pragma once
// The closed-form ball lens (baker/include/caustica/baker/ball_lens.h), for the tests.
#include "caustica/baker/ball_lens.h"

namespace caustica::testing {
using namespace caustica::analytic;
}  // namespace caustica::testing
