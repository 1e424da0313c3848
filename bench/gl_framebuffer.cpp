// The multisampled framebuffer object of baryon_osmesa_bench and its resolve.
#include "bench/gl_framebuffer.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace baryon::bench {
namespace {

template <typename Function>
void look_up(Function& f, const char* name) {
    f = reinterpret_cast<Function>(OSMesaGetProcAddress(name));
    if (!f) throw Error(std::string("OSMesa: the GL has no ") + name);
}

void check_gl(const char* where) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        throw Error(std::string("OSMesa: ") + where + ": GL error " + std::to_string(unsigned(e)));
}

GLint gl_wrap(raster::Wrap w) {
    switch (w) {
    case raster::Wrap::repeat: return GL_REPEAT;
    case raster::Wrap::clamp_to_edge: return GL_CLAMP_TO_EDGE;
    case raster::Wrap::mirrored_repeat: return GL_MIRRORED_REPEAT;
    }
    return GL_REPEAT;
}

GLint gl_min_filter(raster::MinFilter f) {
    switch (f) {
    case raster::MinFilter::nearest: return GL_NEAREST;
    case raster::MinFilter::linear: return GL_LINEAR;
    case raster::MinFilter::nearest_mipmap_nearest: return GL_NEAREST_MIPMAP_NEAREST;
    case raster::MinFilter::linear_mipmap_nearest: return GL_LINEAR_MIPMAP_NEAREST;
    case raster::MinFilter::nearest_mipmap_linear: return GL_NEAREST_MIPMAP_LINEAR;
    case raster::MinFilter::linear_mipmap_linear: return GL_LINEAR_MIPMAP_LINEAR;
    }
    return GL_LINEAR_MIPMAP_LINEAR;
}

GLenum color_format(raster::ColorSpace encoding) {
    return encoding == raster::ColorSpace::srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
}

}  // namespace

FramebufferFunctions FramebufferFunctions::load() {
    FramebufferFunctions f;
    look_up(f.gen_framebuffers, "glGenFramebuffers");
    look_up(f.delete_framebuffers, "glDeleteFramebuffers");
    look_up(f.bind_framebuffer, "glBindFramebuffer");
    look_up(f.check_framebuffer_status, "glCheckFramebufferStatus");
    look_up(f.framebuffer_renderbuffer, "glFramebufferRenderbuffer");
    look_up(f.gen_renderbuffers, "glGenRenderbuffers");
    look_up(f.delete_renderbuffers, "glDeleteRenderbuffers");
    look_up(f.bind_renderbuffer, "glBindRenderbuffer");
    look_up(f.renderbuffer_storage_multisample, "glRenderbufferStorageMultisample");
    look_up(f.get_renderbuffer_parameter, "glGetRenderbufferParameteriv");
    look_up(f.blit_framebuffer, "glBlitFramebuffer");
    look_up(f.get_multisample, "glGetMultisamplefv");
    look_up(f.get_internalformat, "glGetInternalformativ");
    return f;
}

int max_samples() {
    GLint n = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &n);
    check_gl("glGetIntegerv(GL_MAX_SAMPLES)");
    return n;
}

std::vector<int> sample_counts(raster::ColorSpace encoding) {
    const FramebufferFunctions gl = FramebufferFunctions::load();
    GLint n = 0;
    gl.get_internalformat(GL_RENDERBUFFER, color_format(encoding), GL_NUM_SAMPLE_COUNTS, 1, &n);
    std::vector<GLint> counts(static_cast<std::size_t>(std::max(n, 0)));
    if (n > 0)
        gl.get_internalformat(GL_RENDERBUFFER, color_format(encoding), GL_SAMPLES, n,
                              counts.data());
    check_gl("glGetInternalformativ(GL_SAMPLES)");
    return std::vector<int>(counts.begin(), counts.end());
}

GlFramebuffer::GlFramebuffer(int width, int height, int samples, raster::ColorSpace encoding)
    : gl_(FramebufferFunctions::load()),
      width_(width),
      height_(height),
      samples_(samples),
      encoding_(encoding) {
    const GLenum format = color_format(encoding);
    // One sample is an ordinary (not multisampled) renderbuffer: GL's count 0.
    const GLsizei gl_samples = samples > 1 ? samples : 0;
    const int buffer_count = samples > 1 ? 3 : 2;
    gl_.gen_renderbuffers(buffer_count, buffers_);
    const auto storage = [&](GLuint buffer, GLsizei n, GLenum internal_format) {
        gl_.bind_renderbuffer(GL_RENDERBUFFER, buffer);
        gl_.renderbuffer_storage_multisample(GL_RENDERBUFFER, n, internal_format, width, height);
        GLint given = 0;
        gl_.get_renderbuffer_parameter(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &given);
        if (given != n)
            throw Error("OSMesa: asked for a renderbuffer with " + std::to_string(n) +
                        " samples, the GL gave " + std::to_string(given));
    };
    storage(buffers_[0], gl_samples, format);
    storage(buffers_[1], gl_samples, GL_DEPTH_COMPONENT24);
    check_gl("renderbuffer storage");

    const auto attach = [&](GLuint& fbo, GLuint color, GLuint depth) {
        gl_.gen_framebuffers(1, &fbo);
        gl_.bind_framebuffer(GL_FRAMEBUFFER, fbo);
        gl_.framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        if (depth)
            gl_.framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                         depth);
        const GLenum status = gl_.check_framebuffer_status(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE)
            throw Error("OSMesa: the framebuffer object with " + std::to_string(samples) +
                        " samples is incomplete (status " + std::to_string(unsigned(status)) + ")");
    };
    attach(draw_, buffers_[0], buffers_[1]);
    if (samples > 1) {
        storage(buffers_[2], 0, format);
        attach(resolved_, buffers_[2], 0);
    } else {
        resolved_ = draw_;
    }
    check_gl("framebuffer set-up");
}

GlFramebuffer::~GlFramebuffer() {
    gl_.bind_framebuffer(GL_FRAMEBUFFER, 0);
    if (resolved_ != draw_) gl_.delete_framebuffers(1, &resolved_);
    gl_.delete_framebuffers(1, &draw_);
    gl_.delete_renderbuffers(samples_ > 1 ? 3 : 2, buffers_);
}

void GlFramebuffer::bind_for_drawing() const {
    gl_.bind_framebuffer(GL_FRAMEBUFFER, draw_);
    if (samples_ > 1)
        glEnable(GL_MULTISAMPLE);
    else
        glDisable(GL_MULTISAMPLE);
    // With GL_FRAMEBUFFER_SRGB on, GL encodes what it writes to an sRGB buffer (clears too) and
    // decodes what it reads back for blending and the resolve.
    if (encoding_ == raster::ColorSpace::srgb)
        glEnable(GL_FRAMEBUFFER_SRGB);
    else
        glDisable(GL_FRAMEBUFFER_SRGB);
}

void GlFramebuffer::resolve() const {
    if (samples_ == 1) return;
    gl_.bind_framebuffer(GL_READ_FRAMEBUFFER, draw_);
    gl_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, resolved_);
    gl_.blit_framebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                         GL_NEAREST);
}

std::vector<std::uint8_t> GlFramebuffer::read() const {
    std::vector<std::uint8_t> rgba(std::size_t(width_) * std::size_t(height_) * 4);
    gl_.bind_framebuffer(GL_READ_FRAMEBUFFER, resolved_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // The bytes as stored: an sRGB buffer is read without decoding it, since the PNG holds the
    // same encoding.
    glDisable(GL_FRAMEBUFFER_SRGB);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    check_gl("glReadPixels");
    bind_for_drawing();
    return rgba;
}

std::vector<glm::vec2> GlFramebuffer::sample_positions() const {
    gl_.bind_framebuffer(GL_FRAMEBUFFER, draw_);
    std::vector<glm::vec2> positions(static_cast<std::size_t>(samples_));
    for (int s = 0; s < samples_; ++s) {
        GLfloat p[2] = {};
        gl_.get_multisample(GL_SAMPLE_POSITION, GLuint(s), p);
        positions[std::size_t(s)] = glm::vec2(p[0], p[1]);
    }
    check_gl("glGetMultisamplefv(GL_SAMPLE_POSITION)");
    return positions;
}

GlTexture::GlTexture(const raster::TextureBinding& binding) {
    PFNGLGENERATEMIPMAPPROC generate_mipmap = nullptr;
    look_up(generate_mipmap, "glGenerateMipmap");
    const raster::TextureLevel& base = binding.texture->base();
    // The texels are linear; encoded back to sRGB bytes they are the file's bytes again (the
    // decode is the exact inverse on 8-bit values).
    std::vector<std::uint8_t> bytes(std::size_t(base.width) * std::size_t(base.height) * 4);
    for (std::size_t i = 0; i < base.texels.size(); ++i) {
        const glm::vec4& t = base.texels[i];
        bytes[4 * i + 0] = raster::srgb_byte(t.x);
        bytes[4 * i + 1] = raster::srgb_byte(t.y);
        bytes[4 * i + 2] = raster::srgb_byte(t.z);
        bytes[4 * i + 3] = raster::to_byte(t.w);
    }
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Rows top first, as Baryon's v grows downward from the first row: GL's t = v then reads the
    // same texel, GL's row 0 being the first one uploaded.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, base.width, base.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, bytes.data());
    generate_mipmap(GL_TEXTURE_2D);
    const raster::Sampler& s = binding.sampler;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, gl_wrap(s.wrap_s));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, gl_wrap(s.wrap_t));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                    s.mag == raster::MagFilter::nearest ? GL_NEAREST : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, gl_min_filter(s.min));
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glEnable(GL_TEXTURE_2D);
    check_gl("texture upload");
}

GlTexture::~GlTexture() { glDeleteTextures(1, &texture_); }

}  // namespace baryon::bench
