# sim/speech/: text to speech (espeak-ng), the room's acoustics, speech
# recognition (pocketsphinx) and the check of what was heard.
add_library(plansim_speech STATIC
  message.cpp
  message_check.cpp
  recognizer.cpp
  resampler.cpp
  noise_floor.cpp
  room_acoustics.cpp
  sibilance.cpp
  speech_channel.cpp
  spoken_number.cpp
  synthesizer.cpp
  voicing.cpp
  wav.cpp)
target_compile_features(plansim_speech PUBLIC cxx_std_20)
target_link_libraries(plansim_speech PUBLIC Threads::Threads PRIVATE plansim::espeak plansim::sphinx)
