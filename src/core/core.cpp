// Anchor translation unit for the header-only core module.
#include "core/error.h"
#include "core/random.h"
#include "core/rgb.h"
#include "core/vec.h"
