#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planning/pddl/model.hpp"
#include "server/mission/mission_text.hpp"
#include "server/mission_manager.hpp"
#include "web_api/error.hpp"
#include "web_api/kb_resources.hpp"
#include "web_api/request_json.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {
namespace {

using nlohmann::json;
using server::MissionManager;
using server::MissionRecord;

const char* kId = "(m[0-9]+)";

json or_null(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }

// `run`: the mission's live run, whose goals are newer than the stored ones.
json mission_json(const MissionRecord& r, const std::shared_ptr<mission::MissionRun>& run) {
    std::string url = "/missions/" + r.id;
    const bool live = run != nullptr;
    return {{"id", r.id},
            {"url", url},
            {"status", r.status},
            {"reason", r.reason},
            {"world", r.world},
            {"spec", r.spec},
            {"created_at", r.created_at},
            {"started_at", or_null(r.started_at)},
            {"finished_at", or_null(r.finished_at)},
            {"sim_duration", r.sim_duration},
            {"replans", r.replans},
            {"goals", run ? run->goals() : r.goals},
            {"live", live},
            {"links",
             {{"self", url},
              {"cancel", url + "/cancel"},
              {"events", url + "/events"},
              {"plans", url + "/plans"},
              {"kb", url + "/kb/domain"},
              {"faults", url + "/faults"},
              {"video", url + "/video"},
              {"snapshots", url + "/snapshots"}}}};
}

// A mission said in words that cannot be mapped: 400 naming the words, with
// the nearest valid name or the readings of an ambiguous sentence.
ApiError text_error(const mission::TextError& e) {
    json details = {{"field", "text"}, {"phrase", e.phrase()}};
    if (!e.suggestion().empty()) details["suggestion"] = e.suggestion();
    if (!e.readings().empty()) details["readings"] = e.readings();
    return ApiError(400, "not_understood", e.what(), details);
}

// POST /missions and /missions/parse answer the same faults the same way.
template <typename Submit>
auto answering_spec_errors(Submit submit) {
    try {
        return submit();
    } catch (const mission::TextError& e) {
        throw text_error(e);
    } catch (const mission::SpecError& e) {
        throw spec_error(e);
    } catch (const mission::WorldError& e) {
        throw ApiError(422, "world_unusable", e.what(), {{"field", "world"}});
    } catch (const server::QueueFull& e) {
        throw ApiError::busy(503, std::string(e.what()) + "; retry later", e.retry_after_s());
    } catch (const server::DiskFull& e) {
        throw ApiError(507, "insufficient_storage", e.what());
    }
}

bool is_audio(const httplib::Request& req) {
    const std::string type = req.get_header_value("Content-Type");
    return type.rfind("audio/wav", 0) == 0 || type.rfind("audio/x-wav", 0) == 0 ||
           type.rfind("audio/wave", 0) == 0;
}

// A spoken mission's other fields come in the query: ?world=campus&seed=3.
json spoken_spec(const httplib::Request& req) {
    json spec = json::object();
    for (const auto& [key, value] : req.params) {
        if (key == "world") {
            spec["world"] = value;
        } else if (key == "seed") {
            spec["seed"] = query_integer("seed", value, true, 1, 0, std::numeric_limits<std::int64_t>::max());
        } else {
            throw ApiError::invalid_field(key,
                                          "a spoken mission takes world and seed in the query; "
                                          "post JSON with \"text\" for more");
        }
    }
    return spec;
}

class Missions {
public:
    explicit Missions(RouteContext& ctx) : ctx_(ctx), m_(ctx.missions) {}

    MissionRecord record(const std::string& id) const {
        auto r = m_.store().get(id);
        if (!r) throw ApiError::not_found("mission " + id);
        return *r;
    }

    // The run of a mission a worker has started; 409 before and after.
    std::shared_ptr<mission::MissionRun> live(const std::string& id) const {
        auto run = m_.live(id);
        if (run) return run;
        MissionRecord r = record(id);
        if (r.status == "queued") throw ApiError::conflict("mission " + id + " has not started yet");
        throw ApiError::conflict("mission " + id + " is " + r.status +
                                 ": its knowledge base and simulation are gone");
    }

    // Reads the mission's knowledge base: the live one while it runs, its
    // last state (kept as PDDL at the end) afterwards; 409 before it starts
    // and for a mission that ended without one (interrupted).
    template <class F>
    json read_knowledge(const std::string& id, F&& read) const {
        if (auto run = m_.live(id)) return run->with_knowledge_base(read);
        const auto dir = m_.store().artifact_dir(id);
        const auto domain = dir / mission::MissionRun::kFinalDomain,
                   problem = dir / mission::MissionRun::kFinalProblem;
        if (record(id).status == "queued" || !std::filesystem::exists(domain) ||
            !std::filesystem::exists(problem))
            live(id);  // throws the 409 that says why
        pddl::Model model = pddl::load_model_files(domain.string(), problem.string());
        const knowledge::KnowledgeBase kb(std::move(model.domain), model.problem);
        return read(kb);
    }

    // The mission's artifacts of `kind` ("" for all), in the order they were made.
    std::vector<server::ArtifactRecord> artifacts(const std::string& id, const std::string& kind) const {
        std::vector<server::ArtifactRecord> out;
        const auto dir = m_.store().artifact_dir(id);
        if (auto run = m_.live(id)) {
            for (const auto& a : run->artifacts())
                if (kind.empty() || a.kind == kind)
                    out.push_back({a.kind, a.path.lexically_proximate(dir), a.sim_time});
        } else {
            record(id);
            for (const auto& a : m_.store().artifacts(id))
                if (kind.empty() || a.kind == kind) out.push_back(a);
        }
        return out;
    }

    // Why a mission has no video: the spec turned it off, it is still
    // running (the video is closed when it ends), or its world has nothing to draw.
    std::string why_no_video(const std::string& id) const {
        const MissionRecord r = record(id);
        const json render = r.spec.value("render", json::object());
        if (render.contains("video") && render["video"] == false)
            return "mission " + id + " has no video: its spec turned it off (\"render\": {\"video\": false})";
        if (m_.live(id) || r.status == "queued")
            return "mission " + id + " is " + r.status + ": its video is written when it ends";
        return "mission " + id + " has no video: world " + r.world +
               " has no geometry to draw, or the mission ended before its first frame";
    }

    // The file of a stored artifact; 410 Gone, saying when and why, for one
    // removed to keep the server under its total artifact quota.
    std::filesystem::path artifact_file(const std::string& id, const server::ArtifactRecord& a) const {
        if (!a.removed_at.empty())
            throw ApiError(410, "artifact_removed",
                           "the " + a.kind + " " + a.path.filename().string() + " of mission " + id +
                               " was removed at " + a.removed_at + ": " + a.removed_reason,
                           {{"removed_at", a.removed_at}, {"reason", a.removed_reason}});
        return m_.store().artifact_dir(id) / a.path;
    }

    MissionManager& manager() { return m_; }
    RouteContext& ctx() { return ctx_; }

private:
    RouteContext& ctx_;
    MissionManager& m_;
};

// A Range none of whose parts lies in the file: 416, with the size, as RFC
// 9110 says. (cpp-httplib, as Debian 12 has it, answers such a range with a
// 206 whose Content-Length wraps round below zero.)
bool satisfiable(const httplib::Request& req, std::uintmax_t size) {
    if (!req.has_header("Range")) return true;
    const std::string range = req.get_header_value("Range");
    if (range.rfind("bytes=", 0) != 0) return true;  // a unit we do not know: the whole file
    std::stringstream parts(range.substr(6));
    std::string part;
    while (std::getline(parts, part, ',')) {
        part.erase(0, std::min(part.size(), part.find_first_not_of(' ')));
        const std::size_t dash = part.find('-');
        const bool suffix = dash == 0;  // "-500": the last 500 bytes
        const std::string number = suffix ? part.substr(1) : part.substr(0, dash);
        std::uintmax_t n = 0;
        const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), n);
        if (dash == std::string::npos || ec != std::errc() || end != number.data() + number.size())
            return true;  // not a range we can judge: cpp-httplib's to answer
        if (suffix ? n > 0 && size > 0 : n < size) return true;
    }
    return false;
}

void serve_file(const httplib::Request& req, httplib::Response& res, const std::filesystem::path& file,
                const std::string& type) {
    std::error_code ec;
    auto size = std::filesystem::file_size(file, ec);
    if (ec) throw ApiError::not_found("artifact file");
    if (!satisfiable(req, size)) {
        // cpp-httplib would apply the request's ranges to the error body too
        // (and rewrite Content-Range): the ranges are spent here.
        const_cast<httplib::Request&>(req).ranges.clear();
        throw ApiError(416, "range_not_satisfiable",
                       "no part of the range lies within the file's " + std::to_string(size) + " bytes",
                       {{"content_range", "bytes */" + std::to_string(size)}});
    }
    // cpp-httplib answers Range requests (206, Content-Range, 416) itself
    // for a provider with a known length: a browser can seek in the video.
    auto in = std::make_shared<std::ifstream>(file, std::ios::binary);
    res.set_content_provider(size, type, [in](size_t offset, size_t length, httplib::DataSink& sink) {
        std::vector<char> buf(std::min<size_t>(length, 1 << 16));
        in->clear();
        in->seekg(static_cast<std::streamoff>(offset));
        in->read(buf.data(), static_cast<std::streamsize>(buf.size()));
        std::streamsize got = in->gcount();
        if (got <= 0) return false;
        sink.write(buf.data(), static_cast<size_t>(got));
        return true;
    });
}

void add_mission_resources(Router& router, std::shared_ptr<Missions> ms);
void add_event_routes(Router& router, std::shared_ptr<Missions> ms);
void add_kb_routes(Router& router, std::shared_ptr<Missions> ms);
void add_artifact_routes(Router& router, std::shared_ptr<Missions> ms);

void add_mission_resources(Router& router, std::shared_ptr<Missions> ms) {
    router.post("/missions", [ms](const httplib::Request& req, httplib::Response& res) {
        const MissionRecord r = answering_spec_errors([&] {
            return is_audio(req) ? ms->manager().submit(spoken_spec(req), req.body)
                                 : ms->manager().submit(json_body(req));
        });
        res.set_header("Location", "/missions/" + r.id);
        send_json(res, 202, mission_json(r, ms->manager().live(r.id)));
    });
    // The spec a body would run, without running it: how a sentence was read.
    router.post("/missions/parse", [ms](const httplib::Request& req, httplib::Response& res) {
        const json spec = answering_spec_errors([&] {
            return is_audio(req) ? ms->manager().parse(spoken_spec(req), req.body)
                                 : ms->manager().parse(json_body(req));
        });
        send_json(res, 200, {{"spec", spec}});
    });
    router.get("/missions", [ms](const httplib::Request& req, httplib::Response& res) {
        server::MissionFilter f;
        if (req.has_param("status")) {
            std::string s = req.get_param_value("status");
            if (!mission::parse_mission_status(s))
                throw ApiError::invalid_field("status", "unknown status '" + s + "'");
            f.status = s;
        }
        if (req.has_param("world")) f.world = req.get_param_value("world");
        if (req.has_param("campaign")) f.campaign = req.get_param_value("campaign");
        f.limit = query_integer("limit", req.get_param_value("limit"), req.has_param("limit"), 50, 1, 1000);
        f.offset = query_integer("offset", req.get_param_value("offset"), req.has_param("offset"), 0, 0,
                                 std::numeric_limits<std::int64_t>::max() / 2);
        std::int64_t total = 0;
        json list = json::array();
        for (const auto& r : ms->manager().store().list(f, total))
            list.push_back(mission_json(r, ms->manager().live(r.id)));
        send_json(res, 200, {{"missions", list}, {"total", total}, {"limit", f.limit}, {"offset", f.offset}});
    });
    router.get(std::string("/missions/") + kId, [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        send_json(res, 200, mission_json(ms->record(id), ms->manager().live(id)));
    });
    router.post(std::string("/missions/") + kId + "/cancel",
                [ms](const httplib::Request& req, httplib::Response& res) {
                    std::string id = req.matches[1];
                    switch (ms->manager().cancel(id)) {
                        case MissionManager::CancelResult::not_found:
                            throw ApiError::not_found("mission " + id);
                        case MissionManager::CancelResult::already_finished:
                            throw ApiError::conflict("mission " + id + " has already finished (" +
                                                     ms->record(id).status + ")");
                        default: break;
                    }
                    send_json(res, 202, mission_json(ms->record(id), ms->manager().live(id)));
                });
    router.get(std::string("/missions/") + kId + "/plans",
               [ms](const httplib::Request& req, httplib::Response& res) {
                   std::string id = req.matches[1];
                   auto run = ms->manager().live(id);
                   std::vector<json> plans;
                   if (run)
                       plans = run->plans();
                   else {
                       ms->record(id);
                       plans = ms->manager().store().plans(id);
                   }
                   send_json(res, 200, {{"plans", plans}});
               });
    router.post(std::string("/missions/") + kId + "/faults",
                [ms](const httplib::Request& req, httplib::Response& res) {
                    std::string id = req.matches[1];
                    json body = json_body(req);
                    auto run = ms->live(id);
                    sim::FaultSpec fault;
                    try {  // parse_fault's FieldError is the router's 400
                        fault = run->inject_fault(sim::parse_fault(body, ""));
                    } catch (const mission::SpecError& e) {
                        throw spec_error(e);
                    }
                    send_json(res, 202, {{"fault", sim::to_json(fault)}});
                });
}

std::string sse_frame(const server::StoredEvent& e) {
    json j = {{"seq", e.seq},
              {"sim_time", e.sim_time},
              {"wall_time", e.wall_time},
              {"type", e.type},
              {"data", e.data}};
    return "id: " + std::to_string(e.seq) + "\nevent: " + e.type + "\ndata: " + j.dump() + "\n\n";
}

}  // namespace

ApiError spec_error(const mission::SpecError& e) {
    if (const auto& where = e.where())
        return ApiError(
            422, "pddl_error", e.what(),
            {{"field", e.field()}, {"item", e.field()}, {"line", where->line}, {"column", where->column}});
    return ApiError(400, "invalid_field", e.what(), {{"field", e.field()}});
}

void StreamSeats::take(const std::string& client) {
    std::lock_guard lock(mutex_);
    if (open_ >= max_total_)
        throw ApiError::busy(503, "all " + std::to_string(max_total_) + " event streams are open", 5);
    std::size_t& mine = per_client_[client];
    if (mine >= max_per_client_)
        throw ApiError::busy(429,
                             client + " has " + std::to_string(mine) +
                                 " event streams open, the limit per client; close one first",
                             5);
    ++mine;
    ++open_;
}

void StreamSeats::release(const std::string& client) {
    std::lock_guard lock(mutex_);
    --open_;
    if (--per_client_[client] == 0) per_client_.erase(client);
}

namespace {

void add_event_routes(Router& router, std::shared_ptr<Missions> ms) {
    router.get(std::string("/missions/") + kId + "/events", [ms](const httplib::Request& req,
                                                                 httplib::Response& res) {
        std::string id = req.matches[1];
        ms->record(id);
        std::int64_t after = query_integer("after", req.get_param_value("after"), req.has_param("after"), -1,
                                           -1, std::numeric_limits<std::int64_t>::max());
        bool stream = req.get_header_value("Accept").find("text/event-stream") != std::string::npos ||
                      req.get_param_value("stream") == "true" || req.get_param_value("stream") == "1";
        if (!stream) {
            std::int64_t limit =
                query_integer("limit", req.get_param_value("limit"), req.has_param("limit"), 1000, 1, 10000);
            // The status first: a mission's events are all stored before it
            // is marked final, so a final status read before the events
            // means the page holds the last of them. Read after, it could
            // turn final between the two reads and cut the list short.
            const bool final_status = server::is_final_status(ms->record(id).status);
            auto events = ms->manager().store().events(id, after, limit);
            json list = json::array();
            for (const auto& e : events)
                list.push_back({{"seq", e.seq},
                                {"sim_time", e.sim_time},
                                {"wall_time", e.wall_time},
                                {"type", e.type},
                                {"data", e.data}});
            bool finished = final_status && static_cast<std::int64_t>(events.size()) < limit;
            send_json(res, 200,
                      {{"events", list},
                       {"next_after", events.empty() ? after : events.back().seq},
                       {"finished", finished}});
            return;
        }
        if (req.has_header("Last-Event-ID"))
            after = query_integer("Last-Event-ID", req.get_header_value("Last-Event-ID"), true, -1, -1,
                                  std::numeric_limits<std::int64_t>::max());
        auto& ctx = ms->ctx();
        ctx.streams.take(req.remote_addr);
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Accel-Buffering", "no");
        struct Cursor {
            std::int64_t after;
            std::uint64_t generation = 0;
            int idle_waits = 0;
        };
        auto cursor = std::make_shared<Cursor>(Cursor{after});
        res.set_chunked_content_provider(
            "text/event-stream",
            [ms, id, cursor](size_t, httplib::DataSink& sink) {
                auto& m = ms->manager();
                std::uint64_t generation = m.generation();
                bool final_before = server::is_final_status(ms->record(id).status);
                auto events = m.store().events(id, cursor->after, 500);
                for (const auto& e : events) {
                    std::string frame = sse_frame(e);
                    if (!sink.write(frame.data(), frame.size())) return false;
                    cursor->after = e.seq;
                }
                if (!events.empty()) {
                    cursor->idle_waits = 0;
                    return true;
                }
                if (final_before || ms->ctx().stopping) {
                    // Every event was stored before the end was: nothing more will come.
                    std::string end =
                        "event: end\ndata: " + json({{"status", ms->record(id).status}}).dump() + "\n\n";
                    sink.write(end.data(), end.size());
                    sink.done();
                    return true;
                }
                m.wait_for_change(generation, std::chrono::milliseconds(500));
                if (++cursor->idle_waits >= 30) {  // a comment every ~15 s keeps proxies from closing it
                    cursor->idle_waits = 0;
                    static const std::string ping = ": keep-alive\n\n";
                    if (!sink.write(ping.data(), ping.size())) return false;
                }
                return true;
            },
            [&ctx, client = req.remote_addr](bool) { ctx.streams.release(client); });
    });
}

void add_kb_routes(Router& router, std::shared_ptr<Missions> ms) {
    const std::string base = std::string("/missions/") + kId + "/kb/";
    router.get(
        base + "(domain|types|predicates|functions|operators|instances|propositions|fluents|goals|metric)",
        [ms](const httplib::Request& req, httplib::Response& res) {
            std::string resource = req.matches[2];
            std::string filter;
            for (const char* p : {"type", "predicate", "function"})
                if (req.has_param(p)) filter = req.get_param_value(p);
            send_json(res, 200, ms->read_knowledge(req.matches[1], [&](const knowledge::KnowledgeBase& kb) {
                return kb_read(kb, resource, filter);
            }));
        });
    router.get(base + "operators/([^/]+)", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string name = req.matches[2];
        send_json(res, 200, ms->read_knowledge(req.matches[1], [&](const knowledge::KnowledgeBase& kb) {
            return kb_operator(kb, name);
        }));
    });
    router.post(base + "query", [ms](const httplib::Request& req, httplib::Response& res) {
        json body = json_body(req);
        send_json(res, 200, ms->read_knowledge(req.matches[1], [&](const knowledge::KnowledgeBase& kb) {
            return kb_query(kb, body);
        }));
    });
    for (auto [path, item, field] :
         {std::tuple{"facts", KbItem::fact, "fact"}, std::tuple{"goals", KbItem::goal, "goal"}}) {
        auto text_of = [field](const httplib::Request& req) {
            if (req.has_param(field)) return req.get_param_value(field);
            json body = json_body(req);
            sim::ObjectReader fields(body, "");
            std::string text = bounded_string(fields, field, 1 << 16);
            fields.finish();
            return text;
        };
        router.post(base + path, [ms, item, text_of](const httplib::Request& req, httplib::Response& res) {
            std::string text = text_of(req);
            auto run = ms->live(req.matches[1]);
            send_json(res, 201, run->with_knowledge_base([&](knowledge::KnowledgeBase& kb) {
                return kb_update(kb, item, true, text);
            }));
        });
        router.del(base + path, [ms, item, text_of](const httplib::Request& req, httplib::Response& res) {
            std::string text = text_of(req);
            auto run = ms->live(req.matches[1]);
            send_json(res, 200, run->with_knowledge_base([&](knowledge::KnowledgeBase& kb) {
                return kb_update(kb, item, false, text);
            }));
        });
    }
}

void add_artifact_routes(Router& router, std::shared_ptr<Missions> ms) {
    const std::string base = std::string("/missions/") + kId;
    router.get(base + "/video", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        auto videos = ms->artifacts(id, "video");
        if (videos.empty()) throw ApiError(404, "not_found", ms->why_no_video(id));
        serve_file(req, res, ms->artifact_file(id, videos.back()), "video/mp4");
    });
    router.get(base + "/artifacts", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        json list = json::array();
        auto all = ms->artifacts(id, "");
        for (std::size_t n = 0; n < all.size(); ++n) {
            json entry = {{"n", n},
                          {"kind", all[n].kind},
                          {"name", all[n].path.filename().string()},
                          {"sim_time", all[n].sim_time},
                          {"url", "/missions/" + id + "/artifacts/" + std::to_string(n)}};
            if (!all[n].removed_at.empty()) entry["removed_at"] = all[n].removed_at;
            list.push_back(std::move(entry));
        }
        send_json(res, 200, {{"artifacts", list}});
    });
    router.get(base + "/artifacts/([0-9]+)", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        auto all = ms->artifacts(id, "");
        const std::size_t n = path_index(req.matches[2], "artifact");
        if (n >= all.size()) throw ApiError::not_found("artifact " + std::string(req.matches[2]));
        static const std::map<std::string, std::string> types = {
            {"video", "video/mp4"}, {"snapshot", "image/png"}, {"audio", "audio/wav"}};
        auto type = types.find(all[n].kind);
        serve_file(req, res, ms->artifact_file(id, all[n]),
                   type == types.end() ? "text/plain" : type->second);
    });
    router.get(base + "/snapshots", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        json list = json::array();
        auto shots = ms->artifacts(id, "snapshot");
        for (std::size_t n = 0; n < shots.size(); ++n)
            list.push_back({{"n", n},
                            {"sim_time", shots[n].sim_time},
                            {"url", "/missions/" + id + "/snapshots/" + std::to_string(n)}});
        send_json(res, 200, {{"snapshots", list}});
    });
    router.get(base + "/snapshots/([0-9]+)", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        auto shots = ms->artifacts(id, "snapshot");
        const std::size_t n = path_index(req.matches[2], "snapshot");
        if (n >= shots.size()) throw ApiError::not_found("snapshot " + std::string(req.matches[2]));
        serve_file(req, res, ms->artifact_file(id, shots[n]), "image/png");
    });
    router.post(base + "/snapshots", [ms](const httplib::Request& req, httplib::Response& res) {
        std::string id = req.matches[1];
        auto run = ms->live(id);
        try {
            run->render_snapshot_now();
        } catch (const std::runtime_error& e) {
            // The mission renders nothing (its spec asks for no video or
            // snapshots), it reached its artifact quota, or it ended meanwhile.
            throw ApiError::conflict(std::string("cannot render: ") + e.what());
        }
        auto shots = ms->artifacts(id, "snapshot");
        std::size_t n = shots.size() - 1;
        send_json(res, 201,
                  {{"n", n},
                   {"sim_time", shots.back().sim_time},
                   {"url", "/missions/" + id + "/snapshots/" + std::to_string(n)}});
    });
}

}  // namespace

void add_mission_routes(Router& router, RouteContext& ctx) {
    auto ms = std::make_shared<Missions>(ctx);
    add_mission_resources(router, ms);
    add_event_routes(router, ms);
    add_kb_routes(router, ms);
    add_artifact_routes(router, ms);
}

}  // namespace plansim::web_api
