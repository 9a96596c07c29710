#include "omni/allocator/allocator_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "omni/allocator/allocator_registry.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/stamp_rules.hpp"

namespace omni::allocator {

namespace {
std::uint64_t steady_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

model::WrenchVector demand_of(const msg::WrenchSetpoint& w) {
  model::WrenchVector v;
  v << w.torque_frd_nm[0], w.torque_frd_nm[1], w.torque_frd_nm[2], w.force_frd_n[0],
      w.force_frd_n[1], w.force_frd_n[2];
  return v;
}
}  // namespace

AllocatorPipeline::AllocatorPipeline(const model::VehicleSpec& vehicle, PipelineOptions options)
    : model_(vehicle), check_(model_), lockstep_(options.lockstep) {
  if (!(options.blend_window_s >= 0.0 && options.blend_window_s <= 1.0)) {
    throw std::invalid_argument("blend_window_s must be within [0, 1] s");
  }
  blend_window_ns_ = static_cast<std::uint64_t>(std::llround(options.blend_window_s * 1e9));
  for (std::string_view name : kAllocatorNames) allocators_.push_back(make_allocator(name, model_));
  for (const AllocatorMaker& make : options.extra_allocators) {
    auto extra = make ? make(model_) : nullptr;
    if (!extra || index_of(extra->name()) >= 0) {
      throw std::invalid_argument("an extra allocator is missing or takes a name already used");
    }
    allocators_.push_back(std::move(extra));
  }
  active_ = index_of(options.allocator);
  if (active_ < 0) {
    throw std::invalid_argument("unknown allocator '" + options.allocator +
                                "'; known: " + known_allocators());
  }
  rotors_.rotor_count = model_.rotor_count();
  old_rotors_.rotor_count = model_.rotor_count();
  forget_good_answer();
  reason_.reserve(256);
  fault_.reserve(256);
}

int AllocatorPipeline::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < allocators_.size(); ++i) {
    if (allocators_[i]->name() == name) return static_cast<int>(i);
  }
  return -1;
}

std::string_view AllocatorPipeline::active_allocator() const {
  return allocators_[static_cast<std::size_t>(active_)]->name();
}

std::uint8_t AllocatorPipeline::request_swap(std::string_view name, const char*& reason) {
  const int index = index_of(name);
  if (index < 0) {
    reason_ = "unknown allocator '" + std::string(name) + "'; known: " + known_allocators();
    reason = reason_.c_str();
    return msg::ACK_REJECTED;
  }
  if (const char* why = allocators_[static_cast<std::size_t>(index)]->refuses_mode(last_mode_)) {
    reason_ = why;
    reason = reason_.c_str();
    return msg::ACK_REJECTED;
  }
  if (blending_ || pending_ >= 0) {
    reason_ = "a swap to " + std::string(active_allocator()) +
              " is still being blended in; retry after the blend window";
    reason = reason_.c_str();
    return msg::ACK_REJECTED;
  }
  if (index != active_) pending_ = index;
  reason_ = std::string(name) + (index == active_ ? " is already active" : " from the next wrench");
  reason = reason_.c_str();
  return msg::ACK_ACCEPTED;
}

void AllocatorPipeline::begin_blend_to(int index, bool rotors_running) {
  if (index == active_) return;
  // Back to the allocator a blend is leaving: the same blend, run backwards from the weight it
  // had reached, with both answers still live. Its allocator was run every step of the blend,
  // so it is not reset.
  if (blending_ && rotors_running && index == previous_) {
    const std::uint64_t elapsed = std::min(last_stamp_ns_ - blend_start_ns_, blend_window_ns_);
    std::swap(previous_, active_);
    blend_start_ns_ = last_stamp_ns_ - (blend_window_ns_ - elapsed);
    return;
  }
  previous_ = active_;
  active_ = index;
  allocators_[static_cast<std::size_t>(active_)]->reset();
  // Blend from the last command's stamp, so the first blended wrench already moves by one step.
  blending_ = rotors_running && blend_window_ns_ > 0;
  blend_start_ns_ = last_stamp_ns_;
}

void AllocatorPipeline::answer_rejected(Output& out, const char* reason) {
  ++rejected_;
  ++rejected_in_a_row_;
  out.rejected_because = reason;
  const bool hold = last_armed_ && rejected_in_a_row_ <= kHoldRejected;
  out.answer = !last_armed_ || hold;
  if (!last_armed_) {
    blending_ = false;
    for (auto& a : allocators_) a->reset();
  }
  // rotors_ still holds the last good answer. The rejected demand itself means nothing, so
  // the status reports the held command's own wrench as its demand: nothing unallocated.
  fill_outputs(out, model_.wrench(rotors_), hold, 0);
}

const AllocatorPipeline::Output& AllocatorPipeline::on_wrench(const msg::WrenchSetpoint& w) {
  // Before the repeat filter, which is for one writer's samples: two controllers started together
  // answer a state under the same header.
  if (!source_.follows(w.source_id, w.hdr.clock_id, w.hdr.stamp_ns)) return answer_other_source(w);
  out_.other_source = false;
  // Run again, a repeat would not give its first answer: the seq moves on, and a blend or a
  // warm-started solver has moved with the first.
  out_.repeat = heard_.repeat(w.hdr);
  if (out_.repeat) return out_;
  begin_answer(out_, w);

  // A new time base (DESIGN.md §2) starts the stream over, but only with a wrench that passes its
  // checks: a bad one on another clock would otherwise end a blend or a warm start in flight.
  // Which clock is the HAL's is the controller's to judge (it follows the HAL's hal_status);
  // a second writer's commands stop at the HAL's own clock gate.
  const bool new_clock = order_.started() && w.hdr.clock_id != clock_id_;
  const char* reason = check_.reason_to_reject(w);
  if (!reason && !new_clock)
    reason = msg::stamp_reason(order_.judge(w.hdr.stamp_ns), "stamp_ns went back");
  if (reason) {
    answer_rejected(out_, reason);
    return out_;
  }
  if (new_clock) {
    order_.restart();
    blending_ = false;
    for (auto& a : allocators_) a->reset();
  }
  order_.take(w.hdr.stamp_ns);
  rejected_in_a_row_ = 0;
  clock_id_ = w.hdr.clock_id;
  last_mode_ = w.control_mode;
  const bool armed =
      w.armed && (w.status == msg::WRENCH_ACTIVE || w.status == msg::WRENCH_FAILSAFE);

  if (pending_ >= 0) {
    const int target = pending_;
    pending_ = -1;
    // The mode may have changed since the swap was accepted. Its allocator would be left at once
    // for the fallback, and that blend would start from an answer that never flew, not from the
    // command in force: the swap is dropped and the active allocator goes on.
    if (const char* why = allocators_[static_cast<std::size_t>(target)]->refuses_mode(last_mode_)) {
      out_.fell_back_because = why;
    } else {
      begin_blend_to(target, last_armed_);
    }
  }
  if (const char* why = allocators_[static_cast<std::size_t>(active_)]->refuses_mode(last_mode_)) {
    out_.fell_back_because = why;
    // During a blend the command in force is mostly the allocator being blended out: back to it
    // if it flies this mode, the blend running back from where it stood. A blend from the
    // active allocator's answer alone would start from one that never flew.
    const bool back =
        blending_ && !allocators_[static_cast<std::size_t>(previous_)]->refuses_mode(last_mode_);
    begin_blend_to(back ? previous_ : index_of(kFallbackAllocator), last_armed_);
  }

  const model::WrenchVector demand = demand_of(w);
  std::uint64_t solve_ns = 0;
  if (armed) {
    const std::uint64_t t0 = steady_ns();
    // The model's clamp marks what it had to make finite, in an allocator's own last clamp or
    // in this one, for an allocator that has none.
    rotors_.met_non_finite = false;
    allocators_[static_cast<std::size_t>(active_)]->allocate(demand, rotors_);
    model_.enforce_limits(rotors_);
    bool previous_faulty = false;
    if (blending_) {
      old_rotors_.met_non_finite = false;
      allocators_[static_cast<std::size_t>(previous_)]->allocate(demand, old_rotors_);
      model_.enforce_limits(old_rotors_);
      previous_faulty = old_rotors_.met_non_finite;
    }
    const bool active_faulty = rotors_.met_non_finite;
    if (active_faulty || previous_faulty) {
      hold_after_fault(active_faulty);
    } else {
      if (blending_) {
        blend(w.hdr.stamp_ns);
        model_.enforce_limits(rotors_);  // two clamped answers blended: against rounding only
      }
      good_rotors_ = rotors_;
    }
    solve_ns = steady_ns() - t0;
  } else {
    if (last_armed_) {
      for (auto& a : allocators_) a->reset();
      forget_good_answer();
    }
    blending_ = false;
  }
  last_armed_ = armed;
  last_stamp_ns_ = w.hdr.stamp_ns;
  fill_outputs(out_, demand, armed, solve_ns);
  return out_;
}

void AllocatorPipeline::begin_answer(Output& out, const msg::WrenchSetpoint& w) {
  out.rejected_because = nullptr;
  out.fell_back_because = nullptr;
  out.faulty_answer = nullptr;
  out.answer = true;
  const msg::StampHeader hdr = msg::answering(w.hdr, ++seq_);
  out.command.hdr = hdr;
  out.status.hdr = hdr;
}

const AllocatorPipeline::Output& AllocatorPipeline::answer_other_source(
    const msg::WrenchSetpoint& w) {
  ++other_source_;
  constexpr const char* kWhy =
      "from a second controller on the domain (another source_id): not followed";
  // In lockstep, answered once the followed controller has missed a step (msg::MissedStep), as a
  // rejected wrench of the followed stream is: the held command within its bound, motors safe once
  // disarmed. The answer is built apart: out_ stays the followed one's last, for its repeats.
  other_out_ = Output{};
  other_out_.other_source = true;
  if (lockstep_ && source_.answer_refused(w.hdr.clock_id, w.hdr.stamp_ns)) {
    begin_answer(other_out_, w);
    answer_rejected(other_out_, kWhy);
    return other_out_;
  }
  ++rejected_;
  other_out_.rejected_because = kWhy;
  other_out_.answer = false;
  return other_out_;
}

void AllocatorPipeline::forget_good_answer() {
  // Idle: a fault on a flight's first armed wrench holds nothing from an earlier flight.
  good_rotors_ = RotorSetpoints{};
  model_.enforce_limits(good_rotors_);
}

void AllocatorPipeline::blend(std::uint64_t stamp_ns) {
  // Signed: a blend run back (begin_blend_to) may start before the stream's first stamp.
  const auto since = static_cast<std::int64_t>(stamp_ns - blend_start_ns_);
  const double alpha =
      std::clamp(static_cast<double>(since) / static_cast<double>(blend_window_ns_), 0.0, 1.0);
  if (alpha >= 1.0) blending_ = false;
  for (int i = 0; i < model_.rotor_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    rotors_.thrust_n[k] = (1.0 - alpha) * old_rotors_.thrust_n[k] + alpha * rotors_.thrust_n[k];
    rotors_.tilt_rad[k] = (1.0 - alpha) * old_rotors_.tilt_rad[k] + alpha * rotors_.tilt_rad[k];
    rotors_.thrust_saturation[k] |= old_rotors_.thrust_saturation[k];
    rotors_.tilt_saturation[k] |= old_rotors_.tilt_saturation[k];
  }
}

void AllocatorPipeline::hold_after_fault(bool active_faulty) {
  ++faulty_answers_;
  rotors_ = good_rotors_;
  if (!active_faulty) {
    // The allocator being blended out failed: the one the operator chose stays.
    fault_.assign(allocators_[static_cast<std::size_t>(previous_)]->name());
    fault_.append(" answered a rotor setpoint that is not finite while blending to ");
    fault_.append(active_allocator());
    fault_.append(": the last good command is held, and the blend ends");
  } else {
    fault_.assign(active_allocator());
    fault_.append(" answered a rotor setpoint that is not finite: the last good command is held");
    const int fallback = index_of(kFallbackAllocator);
    if (active_ != fallback) {
      previous_ = active_;
      active_ = fallback;
      allocators_[static_cast<std::size_t>(active_)]->reset();
      fault_.append(", and ");
      fault_.append(kFallbackAllocator);
      fault_.append(" serves from the next wrench");
    }
  }
  blending_ = false;
  out_.faulty_answer = fault_.c_str();
}

void AllocatorPipeline::fill_outputs(Output& out, const model::WrenchVector& demand, bool armed,
                                     std::uint64_t solve_ns) {
  msg::ActuatorCommand& cmd = out.command;
  msg::AllocatorStatus& status = out.status;
  const int n = model_.rotor_count();
  const std::string_view name = active_allocator();
  cmd.rotor_count = static_cast<std::uint8_t>(n);
  cmd.armed = armed;
  cmd.allocator.assign(name);
  status.allocator.assign(name);
  status.rotor_count = cmd.rotor_count;
  status.blending = blending_;
  status.solve_time_ns = static_cast<std::uint32_t>(std::min<std::uint64_t>(solve_ns, UINT32_MAX));
  status.rejected_inputs = rejected_;
  std::fill(std::begin(cmd.thrust_n), std::end(cmd.thrust_n), 0.0);
  std::fill(std::begin(cmd.speed_rad_s), std::end(cmd.speed_rad_s), 0.0);
  std::fill(std::begin(cmd.tilt_rad), std::end(cmd.tilt_rad), 0.0);
  std::fill(std::begin(status.thrust_saturation), std::end(status.thrust_saturation), 0);
  std::fill(std::begin(status.tilt_saturation), std::end(status.tilt_saturation), 0);

  model::WrenchVector achieved = model::WrenchVector::Zero();
  bool flagged = false;
  if (armed) {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const RotorLimits& lim = model_.limits(i);
      cmd.thrust_n[k] = rotors_.thrust_n[k];
      cmd.speed_rad_s[k] = std::min(std::sqrt(rotors_.thrust_n[k] / lim.k_T_n_per_rad2_s2),
                                    std::sqrt(lim.thrust_max_n / lim.k_T_n_per_rad2_s2));
      cmd.tilt_rad[k] = rotors_.tilt_rad[k];
      status.thrust_saturation[k] = rotors_.thrust_saturation[k];
      status.tilt_saturation[k] = rotors_.tilt_saturation[k];
      flagged = flagged || rotors_.thrust_saturation[k] != 0 || rotors_.tilt_saturation[k] != 0;
    }
    achieved = model_.wrench(rotors_);
  }
  const model::WrenchVector missing = demand - achieved;
  for (int a = 0; a < 3; ++a) {
    status.unallocated_torque_frd_nm[a] = missing(a);
    status.unallocated_force_frd_n[a] = missing(3 + a);
  }
  const double miss = missing.cwiseAbs().maxCoeff();
  status.saturated = armed && (flagged || miss > 1e-6 * (1.0 + demand.cwiseAbs().maxCoeff()));
}

}  // namespace omni::allocator
