#include "low/low.h"

int LowTwice() { return 2 * Low(); }
