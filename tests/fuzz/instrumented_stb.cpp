// stb_image and stb_image_write, from the Debian headers, for the fuzzing build only (see
// CMakeLists.txt): compiled with the sanitizers and coverage instrumentation.
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
