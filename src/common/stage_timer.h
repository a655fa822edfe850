// Per-stage wall time (steady clock) for the benches: a StageTimes accumulates milliseconds
// per named stage, a StageTimer adds the time of its scope to one stage. Off = a null
// StageTimes pointer: the timer then reads no clock (one pointer test per scope). ROS-free,
// header-only; not thread-safe (time a stage from one thread, around the parallel part).
//
//   sigma::StageTimes times;                 // owned by the caller (a bench)
//   { sigma::StageTimer t(&times, "detect"); ... }
//   times.ms("detect"); times.json("_ms");  // "detect_ms":1.234,...
#pragma once
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace sigma {

class StageTimes {
 public:
  void add(const std::string& stage, double ms, int calls = 1) {
    for (auto& s : stages_)
      if (s.name == stage) {
        s.ms += ms;
        s.calls += calls;
        return;
      }
    stages_.push_back({stage, ms, calls});
  }
  // Total ms of a stage (0 when never timed) and how many scopes added to it.
  double ms(const std::string& stage) const {
    for (const auto& s : stages_)
      if (s.name == stage) return s.ms;
    return 0;
  }
  int calls(const std::string& stage) const {
    for (const auto& s : stages_)
      if (s.name == stage) return s.calls;
    return 0;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& s : stages_) out.push_back(s.name);
    return out;
  }
  void clear() { stages_.clear(); }
  // "name<suffix>":ms/divisor,... in first-timed order (no braces), e.g. per-frame means.
  std::string json(const std::string& suffix = "_ms", double divisor = 1) const {
    std::string out;
    char buf[64];
    for (const auto& s : stages_) {
      std::snprintf(buf, sizeof(buf), "%.3f", s.ms / divisor);
      if (!out.empty()) out += ',';
      out += '"' + s.name + suffix + "\":" + buf;
    }
    return out;
  }

 private:
  struct Stage {
    std::string name;
    double ms;
    int calls;
  };
  std::vector<Stage> stages_;
};

class StageTimer {
 public:
  using Clock = std::chrono::steady_clock;
  StageTimer(StageTimes* times, const char* stage) : times_(times), stage_(stage) {
    if (times_) t0_ = Clock::now();
  }
  ~StageTimer() { stop(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  // Ends the scope early (the destructor then adds nothing).
  void stop() {
    if (!times_) return;
    times_->add(stage_, std::chrono::duration<double, std::milli>(Clock::now() - t0_).count());
    times_ = nullptr;
  }

 private:
  StageTimes* times_;
  const char* stage_;
  Clock::time_point t0_;
};

}  // namespace sigma
