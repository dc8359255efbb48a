#include "render/gl_context.hpp"

#include <stdexcept>

#include "render/gl.hpp"

namespace plansim::render {
namespace {
constexpr int kBufferSide = 16;
}

GlContext::GlContext() : buffer_(kBufferSide * kBufferSide * 4) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
    make_current();
}

GlContext::~GlContext() { OSMesaDestroyContext(static_cast<OSMesaContext>(context_)); }

void GlContext::make_current() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                           kBufferSide, kBufferSide))
        throw std::runtime_error("OSMesa: cannot make the context current");
}

std::string GlContext::version() const {
    auto text = glGetString(GL_VERSION);
    return text ? reinterpret_cast<const char*>(text) : "";
}

std::string GlContext::renderer() const {
    auto text = glGetString(GL_RENDERER);
    return text ? reinterpret_cast<const char*>(text) : "";
}

}  // namespace plansim::render
