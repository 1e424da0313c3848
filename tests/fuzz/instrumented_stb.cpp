// stb_image, stb_image_write and stb_truetype, from the Debian headers, for the fuzzing build
// only (see CMakeLists.txt): compiled with the sanitizers and coverage instrumentation.
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#define STB_TRUETYPE_IMPLEMENTATION
#include <stb_truetype.h>
