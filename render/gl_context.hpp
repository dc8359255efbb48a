#pragma once
// An offscreen OpenGL 3.3+ core context (OSMesa, llvmpipe). OSMesa contexts
// are current per thread: make one per rendering thread, and use it only on
// the thread that made it current.

#include <string>
#include <vector>

namespace plansim::render {

class GlContext {
public:
    // Creates the context and makes it current on the calling thread. The
    // OSMesa colour buffer is only what the context is bound to: renderers draw
    // into their own framebuffers. Throws std::runtime_error when OSMesa cannot
    // give a 3.3 core context.
    GlContext();
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    void make_current();
    std::string version() const;   // e.g. "4.5 (Core Profile) Mesa 22.3.6"
    std::string renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

private:
    void* context_ = nullptr;  // OSMesaContext; kept opaque so callers need no GL headers
    std::vector<unsigned char> buffer_;
};

}  // namespace plansim::render
