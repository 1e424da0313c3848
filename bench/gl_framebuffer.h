// The framebuffer baryon_osmesa_bench draws into when it multisamples or writes sRGB: colour and
// depth renderbuffers with N samples in a framebuffer object, resolved by glBlitFramebuffer into
// a single-sample colour renderbuffer, which is what is read back.
#pragma once

#include <GL/osmesa.h>
// After osmesa.h, which includes GL/gl.h: the PFNGL... types of the functions past GL 1.x.
#include <GL/glext.h>

#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

#include "raster/color_space.h"
#include "raster/texture.h"

namespace baryon::bench {

// The entry points past OpenGL 1.x that the framebuffer uses. GL/gl.h declares only 1.x without
// GL_GLEXT_PROTOTYPES, so they are looked up through OSMesa as an extension loader would.
struct FramebufferFunctions {
    PFNGLGENFRAMEBUFFERSPROC gen_framebuffers = nullptr;
    PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers = nullptr;
    PFNGLBINDFRAMEBUFFERPROC bind_framebuffer = nullptr;
    PFNGLCHECKFRAMEBUFFERSTATUSPROC check_framebuffer_status = nullptr;
    PFNGLFRAMEBUFFERRENDERBUFFERPROC framebuffer_renderbuffer = nullptr;
    PFNGLGENRENDERBUFFERSPROC gen_renderbuffers = nullptr;
    PFNGLDELETERENDERBUFFERSPROC delete_renderbuffers = nullptr;
    PFNGLBINDRENDERBUFFERPROC bind_renderbuffer = nullptr;
    PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC renderbuffer_storage_multisample = nullptr;
    PFNGLGETRENDERBUFFERPARAMETERIVPROC get_renderbuffer_parameter = nullptr;
    PFNGLBLITFRAMEBUFFERPROC blit_framebuffer = nullptr;
    PFNGLGETMULTISAMPLEFVPROC get_multisample = nullptr;
    PFNGLGETINTERNALFORMATIVPROC get_internalformat = nullptr;

    // Throws baryon::Error naming the first entry point the GL lacks.
    static FramebufferFunctions load();
};

// GL_MAX_SAMPLES of the current context: the most samples a renderbuffer may have.
int max_samples();

// The sample counts above one that the current context's GL draws a colour renderbuffer of
// `encoding` with (glGetInternalformativ GL_SAMPLES), largest first. A count between two of
// them is rounded up by Mesa, so only these are what was asked for.
std::vector<int> sample_counts(raster::ColorSpace encoding);

// A width x height framebuffer object with `samples` colour and depth samples per pixel, 8 bits
// per colour channel, encoded as `encoding` (sRGB: GL_SRGB8_ALPHA8 with GL_FRAMEBUFFER_SRGB on,
// so GL encodes what it writes and the resolve averages in linear light), and a 24-bit depth
// buffer. Needs a current context; owns its GL objects.
class GlFramebuffer {
  public:
    // Throws baryon::Error when GL gives another sample count than asked for (Mesa rounds a
    // count up to one its driver supports) or the framebuffer is incomplete.
    GlFramebuffer(int width, int height, int samples, raster::ColorSpace encoding);
    ~GlFramebuffer();
    GlFramebuffer(const GlFramebuffer&) = delete;
    GlFramebuffer& operator=(const GlFramebuffer&) = delete;

    // Makes the multisampled buffer the target of draws and clears, with its encoding enabled.
    void bind_for_drawing() const;
    // Averages the samples of every pixel into the single-sample buffer (a no-op for one
    // sample, which is drawn into directly).
    void resolve() const;
    // The resolved colour as RGBA bytes, row 0 at the bottom (GL's order), as stored.
    std::vector<std::uint8_t> read() const;
    // GL_SAMPLE_POSITION of each sample of the drawing buffer: x right, y up, from the pixel's
    // lower-left corner.
    std::vector<glm::vec2> sample_positions() const;

  private:
    FramebufferFunctions gl_;
    int width_, height_, samples_;
    raster::ColorSpace encoding_;
    GLuint draw_ = 0;         // colour and depth, `samples` each
    GLuint resolved_ = 0;     // single-sample colour; the same as draw_ for one sample
    GLuint buffers_[3] = {};  // colour and depth of draw_, colour of resolved_
};

// A material's base-colour texture as GL samples it: level 0 stored as GL_SRGB8_ALPHA8 (the
// encoded bytes of the image file, which GL decodes to linear light when it samples, as Baryon
// decodes at load), the mip chain made by glGenerateMipmap, and the binding's wrap and filter
// modes. Bound to texture unit 0 and enabled for fixed-function texturing, modulating the
// (lit) vertex colour as Baryon modulates by the texel. Needs a current context.
class GlTexture {
  public:
    explicit GlTexture(const raster::TextureBinding& binding);
    ~GlTexture();
    GlTexture(const GlTexture&) = delete;
    GlTexture& operator=(const GlTexture&) = delete;

  private:
    GLuint texture_ = 0;
};

}  // namespace baryon::bench
