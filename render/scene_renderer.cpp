#include "render/scene_renderer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <opencv2/core.hpp>

#include "render/gl.hpp"
#include "render/line_of_sight.hpp"
#include "render/mesh_file.hpp"
#include "render/text.hpp"
#include "render/triangle_batch.hpp"

namespace plansim::render {
namespace {

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 view_projection;
out vec3 world_position;
out vec3 world_normal;
out vec3 base_color;
void main() {
  world_position = position;
  world_normal = normal;
  base_color = color;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

// Lambert from a high sun plus a sky/ground hemisphere, so no face is black;
// the floor gets a 1 m grid, antialiased by its screen-space derivative.
const char* const kFragmentShader = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
in vec3 base_color;
uniform bool grid;
out vec4 frag_color;
void main() {
  vec3 n = normalize(gl_FrontFacing ? world_normal : -world_normal);
  vec3 sun = normalize(vec3(0.35, -0.45, 0.82));
  float diffuse = max(dot(n, sun), 0.0);
  float sky = 0.5 + 0.5 * n.z;
  vec3 color = base_color;
  if (grid) {
    vec2 cell = abs(fract(world_position.xy - 0.5) - 0.5) / fwidth(world_position.xy);
    float line = clamp(min(cell.x, cell.y), 0.0, 1.0);
    color = mix(color * 0.82, color, line);
  }
  frag_color = vec4(color * (0.30 + 0.25 * sky + 0.55 * diffuse), 1.0);
}
)";

namespace palette {
const glm::vec3 background(0.13f, 0.15f, 0.19f);
const glm::vec3 floor(0.80f, 0.80f, 0.77f);
const glm::vec3 waypoint(1.00f, 0.55f, 0.05f);
const glm::vec3 path(0.10f, 0.45f, 1.00f);
const glm::vec3 trail(0.80f, 0.25f, 0.70f);
const glm::vec3 robot_body(0.22f, 0.24f, 0.30f);
const glm::vec3 robot_top(0.95f, 0.95f, 0.97f);
const glm::vec3 robot_heading(1.00f, 0.20f, 0.15f);
const glm::vec3 robot_halo(1.00f, 0.85f, 0.10f);
const glm::vec3 speech(0.15f, 0.85f, 1.00f);
const glm::vec3 weak_wheel(0.90f, 0.10f, 0.10f);
const glm::vec3 noise(0.85f, 0.15f, 0.55f);
const glm::vec3 wheel(0.06f, 0.06f, 0.07f);
const glm::vec3 spoke(0.85f, 0.85f, 0.85f);
const glm::vec3 barrier(0.85f, 0.08f, 0.08f);
const glm::vec3 obstacle(0.90f, 0.40f, 0.10f);
const glm::vec3 rooms[] = {{0.72f, 0.82f, 0.93f}, {0.78f, 0.90f, 0.76f}, {0.95f, 0.85f, 0.70f},
                           {0.88f, 0.78f, 0.92f}, {0.93f, 0.78f, 0.78f}, {0.76f, 0.90f, 0.90f}};
}  // namespace palette

// The robot is drawn a little larger than a TurtleBot3 Burger (0.1 m radius)
// so it stays legible in the overview of a 40 m campus.
constexpr float kBodyRadius = 0.28f;
constexpr float kBodyHeight = 0.30f;
constexpr float kWheelRadius = 0.12f;
constexpr float kWheelWidth = 0.07f;
// Trail points are a few centimetres apart while the robot drives; one more
// than this from the last was a teleport (a kidnap), and the line breaks there
// rather than cross walls.
constexpr double kTrailBreak = 1.0;
constexpr int kSpeechRings = 2;

glm::vec2 to_glm(Vec2 v) { return {float(v.x), float(v.y)}; }

glm::mat4 placed(Vec2 center, double yaw, glm::vec3 size, float z_bottom) {
    glm::mat4 m = glm::translate(glm::mat4(1), glm::vec3(to_glm(center), z_bottom + size.z / 2));
    m = glm::rotate(m, float(yaw), glm::vec3(0, 0, 1));
    return glm::scale(m, size);
}

unsigned compile(GLenum kind, const char* source) {
    const unsigned shader = glCreateShader(kind);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("scene shader does not compile: ") + log);
    }
    return shader;
}

// Sound rings moving out from the robot while it speaks, one every third of
// its utterance, fading as they widen into the floor.
void add_speech_rings(TriangleBatch& batch, glm::vec2 at, double progress) {
    for (int k = 0; k < kSpeechRings; ++k) {
        const float phase = float(std::fmod(progress * 3 + double(k) / kSpeechRings, 1.0));
        const float inner = kBodyRadius + 0.35f + phase * 0.9f;
        batch.add_ring(at, inner, inner + 0.09f, 0.03f,
                       glm::mix(palette::speech, palette::floor, phase * 0.7f));
    }
}

void add_trail(TriangleBatch& batch, const std::vector<Vec2>& trail) {
    std::vector<glm::vec2> piece;
    for (const Vec2& p : trail) {
        if (!piece.empty() && glm::distance(piece.back(), to_glm(p)) > kTrailBreak) {
            batch.add_ribbon(piece, 0.10f, 0.035f, palette::trail);
            piece.clear();
        }
        piece.push_back(to_glm(p));
    }
    batch.add_ribbon(piece, 0.10f, 0.035f, palette::trail);
}

// A noisy room's outline: four low bars along its walls' feet.
void add_room_outline(TriangleBatch& batch, const Room& room) {
    const double w = room.max.x - room.min.x, h = room.max.y - room.min.y, cx = (room.min.x + room.max.x) / 2,
                 cy = (room.min.y + room.max.y) / 2;
    const float t = 0.25f, z = 0.06f;
    batch.add_box(placed({cx, room.min.y + t / 2}, 0, {float(w), t, z}, 0), palette::noise);
    batch.add_box(placed({cx, room.max.y - t / 2}, 0, {float(w), t, z}, 0), palette::noise);
    batch.add_box(placed({room.min.x + t / 2, cy}, 0, {t, float(h), z}, 0), palette::noise);
    batch.add_box(placed({room.max.x - t / 2, cy}, 0, {t, float(h), z}, 0), palette::noise);
}

const Room* noisy_room(const std::vector<Room>& rooms, const NoisyRoom& noisy) {
    for (const Room& r : rooms)
        if (r.name == noisy.room || r.waypoint == noisy.room) return &r;
    return nullptr;
}

// The rooms drawn as noisy: those a noise fault names, and those loud by the
// world's own account (room.snr_db) that no fault overrides.
std::vector<NoisyRoom> noisy_rooms(const std::vector<Room>& rooms, const FrameState& frame) {
    std::vector<NoisyRoom> out = frame.noisy_rooms;
    for (const Room& room : rooms) {
        const bool faulted = std::any_of(out.begin(), out.end(),
                                         [&](const NoisyRoom& n) { return noisy_room(rooms, n) == &room; });
        if (room.snr_db && !faulted) out.push_back({room.name, *room.snr_db});
    }
    return out;
}

// How many metres one pixel spans on the floor at `at`, across the frame.
float metres_per_pixel(const glm::mat4& view_projection, glm::vec2 at, int cols) {
    auto screen_x = [&](glm::vec3 p) {
        const glm::vec4 clip = view_projection * glm::vec4(p, 1);
        return clip.w > 0.01f ? clip.x / clip.w * 0.5f * float(cols) : 0.0f;
    };
    const float pixels = std::abs(screen_x({at, 0}) - screen_x({at.x + 1, at.y, 0}));
    return pixels > 1e-3f ? 1 / pixels : 0;
}

// `halo` is the halo's outer radius: at least the robot's, more where the
// robot is small in the frame (the whole campus in view), so it stays found.
void add_robot(TriangleBatch& batch, const FrameState& frame, float halo) {
    const Pose2& pose = frame.robot;
    const glm::vec2 at(float(pose.x), float(pose.y));
    batch.add_ring(at, halo - std::max(0.14f, halo * 0.35f), halo, 0.02f, palette::robot_halo);
    if (frame.speech_progress) add_speech_rings(batch, at, *frame.speech_progress);
    glm::mat4 base = glm::translate(glm::mat4(1), glm::vec3(at, 0));
    base = glm::rotate(base, float(pose.yaw), glm::vec3(0, 0, 1));
    batch.add_cylinder(
        glm::scale(glm::translate(base, {0, 0, 0.04f}), {kBodyRadius, kBodyRadius, kBodyHeight}),
        palette::robot_body, 32);
    batch.add_cylinder(glm::scale(glm::translate(base, {0, 0, 0.04f + kBodyHeight}),
                                  {kBodyRadius * 0.9f, kBodyRadius * 0.9f, 0.03f}),
                       palette::robot_top, 32);
    // The heading: a bar from the centre to the front edge, on top.
    batch.add_box(glm::scale(glm::translate(base, {kBodyRadius * 0.45f, 0, 0.08f + kBodyHeight}),
                             {kBodyRadius * 0.95f, 0.08f, 0.04f}),
                  palette::robot_heading);
    for (float side : {1.0f, -1.0f}) {
        const double angle = side > 0 ? frame.left_wheel_angle : frame.right_wheel_angle;
        glm::mat4 hub =
            glm::translate(base, {0, side * (kBodyRadius + kWheelWidth / 2 + 0.01f), kWheelRadius});
        hub = glm::rotate(hub, float(M_PI / 2), glm::vec3(1, 0, 0));  // the cylinder's axis along the axle
        const bool weak = std::any_of(frame.weak_wheels.begin(), frame.weak_wheels.end(),
                                      [&](const WeakWheel& w) { return w.left == (side > 0); });
        batch.add_cylinder(glm::scale(glm::translate(hub, {0, 0, -kWheelWidth / 2}),
                                      {kWheelRadius, kWheelRadius, kWheelWidth}),
                           weak ? palette::weak_wheel : palette::wheel, 20);
        // A spoke on the outer face shows the wheel turning.
        glm::mat4 spoke = glm::rotate(hub, float(angle), glm::vec3(0, 0, 1));
        batch.add_box(glm::scale(glm::translate(spoke, {0, 0, side * (kWheelWidth / 2 + 0.005f)}),
                                 {kWheelRadius * 1.7f, 0.025f, 0.01f}),
                      palette::spoke);
    }
}

}  // namespace

// A framebuffer with a colour and, optionally, a depth renderbuffer.
struct RenderTarget {
    unsigned fbo = 0, color = 0, depth = 0;

    void create(int width, int height, int samples, bool with_depth, const char* what) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &color);
        glBindRenderbuffer(GL_RENDERBUFFER, color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        if (with_depth) {
            glGenRenderbuffers(1, &depth);
            glBindRenderbuffer(GL_RENDERBUFFER, depth);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        }
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error(std::string("OpenGL: the ") + what + " framebuffer is incomplete");
    }
    ~RenderTarget() {
        glDeleteRenderbuffers(1, &color);
        glDeleteRenderbuffers(1, &depth);
        glDeleteFramebuffers(1, &fbo);
    }
};

// Resolves `rect` of the multisampled `from` through `resolve` and reads it
// into `out` (BGR, rect's size).
void read_back(const RenderTarget& from, const RenderTarget& resolve, cv::Rect rect, cv::Mat& out) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve.fbo);
    glBlitFramebuffer(rect.x, rect.y, rect.br().x, rect.br().y, rect.x, rect.y, rect.br().x, rect.br().y,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, int(out.step / out.elemSize()));
    glReadPixels(rect.x, rect.y, rect.width, rect.height, GL_BGR, GL_UNSIGNED_BYTE, out.data);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
}

// The pixels the triangles can cover, with a pixel's margin for antialiased
// edges; the whole frame when any vertex is behind the camera.
cv::Rect screen_bounds(const std::vector<Vertex>& vertices, const glm::mat4& view_projection, int w, int h) {
    const cv::Rect frame(0, 0, w, h);
    glm::vec2 lo(INFINITY), hi(-INFINITY);
    for (const Vertex& v : vertices) {
        const glm::vec4 clip = view_projection * glm::vec4(v.position, 1);
        if (clip.w <= 1e-4f) return frame;
        const glm::vec2 pixel = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(w, h);
        lo = glm::min(lo, pixel);
        hi = glm::max(hi, pixel);
    }
    if (vertices.empty()) return {};
    const cv::Point a(int(std::floor(std::max(lo.x, -1.0f))) - 1, int(std::floor(std::max(lo.y, -1.0f))) - 1);
    const cv::Point b(int(std::ceil(std::min(hi.x, w + 1.0f))) + 1,
                      int(std::ceil(std::min(hi.y, h + 1.0f))) + 1);
    return cv::Rect(a, b) & frame;
}

struct SceneRenderer::Gpu {
    unsigned program = 0;
    int view_projection = -1;
    int grid = -1;
    GpuMesh floor;
    GpuMesh statics;
    GpuMesh dynamics;
    TriangleBatch dynamic_batch;
    // The static scene (floor, campus, rooms, waypoints) as last seen, colour
    // and depth: a fixed camera sees it the same in every frame, so a frame
    // copies it and draws only what moves, instead of shading the campus again.
    RenderTarget static_layer;
    std::optional<glm::mat4> static_view;
    cv::Mat static_image;  // the static layer resolved, BGR
    RenderTarget draw;     // multisampled
    RenderTarget resolve;  // single-sampled, read back

    ~Gpu() { glDeleteProgram(program); }
};

SceneRenderer::SceneRenderer(const SceneDescription& scene, const RenderOptions& options)
    : scene_(scene), options_(options), gpu_(std::make_unique<Gpu>()) {
    if (options.width < 16 || options.height < 16 || options.width > 4096 || options.height > 4096)
        throw std::invalid_argument("render size " + std::to_string(options.width) + "x" +
                                    std::to_string(options.height) + ": width and height must be 16..4096");
    Gpu& g = *gpu_;
    const unsigned vs = compile(GL_VERTEX_SHADER, kVertexShader),
                   fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    g.program = glCreateProgram();
    glAttachShader(g.program, vs);
    glAttachShader(g.program, fs);
    glLinkProgram(g.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    g.view_projection = glGetUniformLocation(g.program, "view_projection");
    g.grid = glGetUniformLocation(g.program, "grid");

    // Multisampled drawing, resolved into a plain buffer to read back.
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const int samples = std::clamp(options.msaa_samples, 0, int(max_samples));
    g.static_layer.create(options.width, options.height, samples, true, "static layer");
    g.draw.create(options.width, options.height, samples, true, "multisampled");
    g.resolve.create(options.width, options.height, 0, false, "resolve");

    TriangleBatch batch;
    const float margin = 2;
    const Vec2 lo = scene.bounds_min, hi = scene.bounds_max;
    batch.add_box(placed({(lo.x + hi.x) / 2, (lo.y + hi.y) / 2}, 0,
                         {float(hi.x - lo.x) + 2 * margin, float(hi.y - lo.y) + 2 * margin, 0.02f}, -0.04f),
                  palette::floor);
    g.floor.upload(batch.vertices());

    batch.clear();
    for (const auto& mesh : scene.meshes) append_mesh_file(mesh.file, batch);
    for (std::size_t i = 0; i < scene.rooms.size(); ++i) {
        const Room& room = scene.rooms[i];
        batch.add_box(placed({(room.min.x + room.max.x) / 2, (room.min.y + room.max.y) / 2}, 0,
                             {float(room.max.x - room.min.x), float(room.max.y - room.min.y), 0.01f}, 0.0f),
                      palette::rooms[i % std::size(palette::rooms)]);
    }
    for (const auto& wp : scene.waypoints) {
        const glm::vec2 at(float(wp.pose.x), float(wp.pose.y));
        batch.add_ring(at, 0.30f, 0.42f, 0.025f, palette::waypoint);
        batch.add_box(
            placed({wp.pose.x + 0.18 * std::cos(wp.pose.yaw), wp.pose.y + 0.18 * std::sin(wp.pose.yaw)},
                   wp.pose.yaw, {0.30f, 0.08f, 0.01f}, 0.02f),
            palette::waypoint);
    }
    g.statics.upload(batch.vertices());
    sight_ = std::make_unique<LineOfSight>(batch.vertices());

    glEnable(GL_DEPTH_TEST);
    glEnable(GL_MULTISAMPLE);
    glDisable(GL_CULL_FACE);  // meshes from other tools do not always wind consistently
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::draw_static_layer(const glm::mat4& mirrored_view_projection) {
    Gpu& g = *gpu_;
    glBindFramebuffer(GL_FRAMEBUFFER, g.static_layer.fbo);
    glClearColor(palette::background.r, palette::background.g, palette::background.b, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    // The campus before the grid floor, so the depth test rejects the floor
    // that the campus's own floor hides before it is shaded.
    glUniform1i(g.grid, 0);
    g.statics.draw();
    glUniform1i(g.grid, 1);
    g.floor.draw();
    g.static_view = mirrored_view_projection;
    g.static_image.create(options_.height, options_.width, CV_8UC3);
    read_back(g.static_layer, g.resolve, {0, 0, options_.width, options_.height}, g.static_image);
}

cv::Mat SceneRenderer::render(const FrameState& frame, const Camera& camera) {
    Gpu& g = *gpu_;
    const int w = options_.width, h = options_.height;
    const View view = camera.view(frame, double(w) / h);
    const glm::mat4 view_projection = view.projection * view.view;

    TriangleBatch& batch = g.dynamic_batch;
    batch.clear();
    add_trail(batch, frame.trail);
    std::vector<glm::vec2> line;
    for (const auto& p : frame.planned_path) line.push_back(to_glm(p));
    batch.add_ribbon(line, 0.16f, 0.045f, palette::path);
    if (!line.empty()) batch.add_ring(line.back(), 0.18f, 0.30f, 0.05f, palette::path);
    for (const auto& o : frame.obstacles)
        batch.add_box(placed(o.center, o.yaw, {float(o.size.x), float(o.size.y), float(o.size.z)}, 0),
                      palette::obstacle);
    for (const auto& name : frame.closed_doors)
        for (const auto& door : scene_.doors)
            if (door.name == name)
                batch.add_box(placed(door.center, door.yaw, {float(door.width), 0.15f, 2.1f}, 0),
                              palette::barrier);
    for (const auto& name : frame.blocked_corridors)
        for (const auto& corridor : scene_.corridors)
            if (corridor.name == name)  // a barrier across the corridor, perpendicular to its run
                batch.add_box(
                    placed(corridor.center, corridor.yaw + M_PI / 2, {float(corridor.width), 0.3f, 1.2f}, 0),
                    palette::barrier);
    for (const NoisyRoom& noisy : noisy_rooms(scene_.rooms, frame))
        if (const Room* room = noisy_room(scene_.rooms, noisy)) add_room_outline(batch, *room);
    // The halo at least 14 pixels across at 480 rows, wherever the camera is.
    const float min_halo = 7.0f * float(h) / 480 *
                           metres_per_pixel(view_projection, {float(frame.robot.x), float(frame.robot.y)}, w);
    add_robot(batch, frame, std::max(kBodyRadius + 0.26f, min_halo));
    g.dynamics.upload(batch.vertices());

    // Drawn upside down, so that GL's bottom-up rows read back as the image's
    // top-down ones with no flip pass; the mirror turns the winding round.
    const glm::mat4 mirrored = glm::scale(glm::mat4(1), glm::vec3(1, -1, 1)) * view_projection;
    glViewport(0, 0, w, h);
    glFrontFace(GL_CW);
    glUseProgram(g.program);
    glUniformMatrix4fv(g.view_projection, 1, GL_FALSE, glm::value_ptr(mirrored));
    if (g.static_view != mirrored) draw_static_layer(mirrored);

    // Only the pixels that what moves may touch are drawn, resolved and read
    // back; the rest of the frame is the static layer's, resolved once.
    const cv::Rect dirty = screen_bounds(batch.vertices(), mirrored, w, h);
    cv::Mat image = g.static_image.clone();
    if (!dirty.empty()) {
        for (const auto& [from, to] :
             {std::pair{g.static_layer.color, g.draw.color}, std::pair{g.static_layer.depth, g.draw.depth}})
            glCopyImageSubData(from, GL_RENDERBUFFER, 0, dirty.x, dirty.y, 0, to, GL_RENDERBUFFER, 0, dirty.x,
                               dirty.y, 0, dirty.width, dirty.height, 1);
        glBindFramebuffer(GL_FRAMEBUFFER, g.draw.fbo);
        glEnable(GL_SCISSOR_TEST);
        glScissor(dirty.x, dirty.y, dirty.width, dirty.height);
        glUniform1i(g.grid, 0);
        g.dynamics.draw();
        glDisable(GL_SCISSOR_TEST);
        cv::Mat region = image(dirty);
        read_back(g.draw, g.resolve, dirty, region);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (const GLenum error = glGetError(); error != GL_NO_ERROR)
        throw std::runtime_error("OpenGL error " + std::to_string(error) + " while rendering a frame");

    draw_labels(image, frame, view);
    return image;
}

namespace {

// Labels are placed in order, each at the first of its candidate offsets
// where it covers none placed before (the dock beside the lobby's waypoint,
// the robot beside a room's name); when none is free, at the last.
class LabelPlacer {
public:
    LabelPlacer(cv::Mat& image, int margin) : image_(image), margin_(margin) {}

    void place(const std::string& text, cv::Point anchor, const TextStyle& style,
               std::initializer_list<cv::Point> offsets) {
        const cv::Size size = text_size(text, style);
        for (auto it = offsets.begin(); it != offsets.end(); ++it) {
            const cv::Point origin = anchor + *it - cv::Point(size.width / 2, 0);
            // With a margin: outlined text reaches past its size, and touching labels read as one.
            const cv::Rect box(origin.x - margin_, origin.y - size.height - margin_, size.width + 2 * margin_,
                               size.height + 2 + 2 * margin_);
            const bool free = std::none_of(placed_.begin(), placed_.end(),
                                           [&](const cv::Rect& other) { return (box & other).area() > 0; });
            if (free || std::next(it) == offsets.end()) {
                draw_text(image_, text, origin, style);
                placed_.push_back(box);
                return;
            }
        }
    }

private:
    cv::Mat& image_;
    int margin_;
    std::vector<cv::Rect> placed_;
};

}  // namespace

void SceneRenderer::draw_labels(cv::Mat& image, const FrameState& frame, const View& view) const {
    const double scale = image.rows / 480.0;
    const glm::mat4 view_projection = view.projection * view.view;
    const glm::vec3 eye(glm::inverse(view.view)[3]);
    // The pixel of a world point, when it is in the frame and no wall hides it.
    auto to_pixel = [&](double x, double y, double z, cv::Point& pixel) {
        const glm::vec4 clip = view_projection * glm::vec4(float(x), float(y), float(z), 1);
        if (clip.w <= 0.01f) return false;
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        if (std::abs(ndc.x) > 1.2f || std::abs(ndc.y) > 1.2f || ndc.z > 1) return false;
        if (!sight_->clear(eye, {float(x), float(y), float(z)})) return false;
        pixel = {int(std::lround((ndc.x * 0.5 + 0.5) * image.cols)),
                 int(std::lround((0.5 - ndc.y * 0.5) * image.rows))};
        return true;
    };
    auto rows = [&](double at_480) { return int(std::lround(at_480 * scale)); };
    LabelPlacer labels(image, rows(3));
    const TextStyle waypoint_style{0.42 * scale, cv::Scalar(255, 255, 255), 1, true};
    for (const auto& wp : scene_.waypoints) {
        cv::Point at;
        if (!to_pixel(wp.pose.x, wp.pose.y, 0.05, at)) continue;
        // A room's own label names it; its waypoint then needs only its name.
        const bool in_room = std::any_of(scene_.rooms.begin(), scene_.rooms.end(),
                                         [&](const Room& r) { return r.waypoint == wp.name; });
        const bool same = std::equal(wp.label.begin(), wp.label.end(), wp.name.begin(), wp.name.end(),
                                     [](char a, char b) { return std::tolower(a) == std::tolower(b); });
        const std::string text = in_room || same ? (same ? wp.label : wp.name) : wp.name + " " + wp.label;
        labels.place(text, at, waypoint_style, {{0, rows(-12)}, {0, rows(26)}});
    }
    const TextStyle room_style{0.40 * scale, cv::Scalar(70, 60, 50), 1, false};
    for (const auto& room : scene_.rooms) {
        cv::Point at;
        // Along the room's south wall, clear of the waypoint near its middle.
        if (to_pixel((room.min.x + room.max.x) / 2, room.min.y + 0.5, 0.02, at))
            labels.place(room.label, at, room_style, {{0, 0}, {0, rows(-14)}});
    }
    const TextStyle noise_style{0.42 * scale, cv::Scalar(140, 40, 220), 1, true};
    for (const NoisyRoom& noisy : noisy_rooms(scene_.rooms, frame))
        if (const Room* room = noisy_room(scene_.rooms, noisy)) {
            char text[48];
            std::snprintf(text, sizeof text, "noise %.0f dB SNR", noisy.snr_db);
            cv::Point at;
            if (to_pixel((room->min.x + room->max.x) / 2, room->max.y - 1.0, 0.05, at))
                labels.place(text, at, noise_style, {{0, 0}, {0, rows(14)}});
        }
    const TextStyle robot_style{0.45 * scale, cv::Scalar(40, 220, 255), 1, true};
    cv::Point at;
    const std::string robot = frame.speech_progress ? scene_.robot_name + " speaking" : scene_.robot_name;
    const int half = text_size(robot, robot_style).width / 2 + rows(14);
    // Beside the robot, on whichever side covers no other label.
    if (to_pixel(frame.robot.x, frame.robot.y, kBodyHeight + 0.1, at))
        labels.place(robot, at, robot_style,
                     {{half, rows(18)},
                      {half, rows(-8)},
                      {-half, rows(18)},
                      {-half, rows(-8)},
                      {half, rows(34)},
                      {-half, rows(34)},
                      {0, rows(-24)},
                      {half, rows(18)}});
}

}  // namespace plansim::render
