#include "server/mission_reader.hpp"

#include "server/mission/mission_text.hpp"
#include "server/mission/world.hpp"
#include "server/mission/world_vocabulary.hpp"
#include "sim/speech/resampler.hpp"
#include "sim/speech/wav.hpp"

namespace plansim::server {
namespace {

mission::CommandVocabulary vocabulary_of(const WorldEntry& world, const pddl::Model& model) {
    return mission::make_vocabulary(mission::load_world(world.folder), model.domain, model.problem);
}

}  // namespace

mission::MissionSpec MissionReader::understand(mission::MissionSpec spec, const WorldEntry& world,
                                               const pddl::Model& model) const {
    if (!spec.text) return spec;
    const mission::UnderstoodMission m = mission::understand_text(*spec.text, vocabulary_of(world, model));
    spec.goals = m.goals;
    spec.goal_order = m.order;
    spec.message_minutes = m.minutes;
    nlohmann::json from = spec.from_text.value_or(nlohmann::json::object());
    from["text"] = *spec.text;
    from["understood"] = m.summary;
    spec.from_text = from;
    spec.text.reset();
    return spec;
}

mission::MissionSpec MissionReader::hear(std::string_view wav, mission::MissionSpec spec,
                                         const WorldEntry& world, const pddl::Model& model) {
    speech::Audio audio;
    try {
        audio = speech::parse_wav(wav, "the audio");
    } catch (const std::runtime_error& e) {
        throw mission::SpecError("audio", e.what());
    }
    if (audio.sample_rate != speech::Recognizer::sample_rate)
        audio = speech::Resampler(audio.sample_rate, speech::Recognizer::sample_rate)(audio);
    // A mission's own PDDL has its own words: its listener is not kept.
    const auto l = spec.domain ? std::make_shared<mission::CommandListener>(vocabulary_of(world, model))
                               : listener(world, model);
    const mission::HeardCommand heard = l->hear(audio);
    spec.text = heard.text;
    spec.from_text = nlohmann::json{
        {"heard_from", "audio"},
        {"transcript", heard.text},
        {"audio_seconds", audio.seconds()},
        {"hearings", heard.hearings},
        {"decode_ms", heard.decode_ms},
        {"rival_margin", heard.rival_margin ? nlohmann::json(*heard.rival_margin) : nlohmann::json(nullptr)},
        {"vote_margin", heard.vote_margin ? nlohmann::json(*heard.vote_margin) : nlohmann::json(nullptr)},
        {"refuted", heard.refuted ? nlohmann::json{{"reading", heard.refuted->reading},
                                                   {"because", heard.refuted->because}}
                                  : nlohmann::json(nullptr)}};
    return understand(std::move(spec), world, model);
}

void MissionReader::forget(const std::string& world) {
    std::lock_guard lock(mutex_);
    listeners_.erase(world);
}

std::shared_ptr<mission::CommandListener> MissionReader::listener(const WorldEntry& world,
                                                                  const pddl::Model& model) {
    std::lock_guard lock(mutex_);
    auto& l = listeners_[world.name];
    if (!l) l = std::make_shared<mission::CommandListener>(vocabulary_of(world, model));
    return l;
}

}  // namespace plansim::server
