#ifndef OMNI_ALLOCATOR_ALLOCATOR_PIPELINE_HPP
#define OMNI_ALLOCATOR_ALLOCATOR_PIPELINE_HPP

// The allocator service's logic, without DDS: one actuator_command and one allocator_status
// per wrench_setpoint (DESIGN §5 rule 1), whatever the wrench holds.
//
// - Every allocator of the registry is built at start-up, so a swap only moves an index and
//   the per-wrench path never allocates.
// - A swap requested by command takes effect at the next wrench. When the rotors are running,
//   the old and the new allocator both run for the blend window (wrench stamp time), and the
//   command moves linearly from the old answer to the new one, so no step is larger than
//   |new - old| * (stamp step / window).
// - A rejected wrench (non-finite, absurd, bad enum, stamp going back) is counted and answered
//   with the last good command for up to kHoldRejected wrenches in a row. Past that, armed, no
//   wrench is answered (Output::answer) until a good one comes, so the HAL's command watchdog
//   (lockstep: its missed steps) starts the HAL's own landing: stopping the motors would drop
//   the vehicle, and flying on the held command flies it open loop. No count of wrenches can
//   say when the HAL has taken over (its timeouts are its own flags), so the silence has no
//   end of its own; only a controller that never sends a good wrench again keeps it, and in
//   lockstep each step then waits out its timeout. Disarmed, a bad wrench is answered with the
//   motors-safe state.
// - A wrench whose control mode the active allocator cannot serve makes the pipeline fall back
//   to pseudo_inverse (blended), because allocating it anyway would drop part of the wrench.
// - An answer that is not finite breaks the allocator's contract (a fault in it, not in the
//   wrench), even where the allocator's own last clamp made it idle thrust: that would tip a
//   flying vehicle over. The last good command goes out again for that wrench. If the active
//   allocator failed, pseudo_inverse serves from the next wrench; if the one being blended out
//   did, the blend ends and the active one stays. Neither is blended, since a blend would carry
//   the faulty answer along.
// - It follows one controller: the source_id of the first wrench it takes. A second controller
//   started beside the flying one (disarmed, answering every state too) had its zero wrenches
//   allocated between the flying one's, and the HAL took their motors-off commands: the vehicle
//   fell from a hover. A wrench from another source is refused and counted until a run of them,
//   with none from the followed source among them, is as long and as wide by its stamps as
//   msg::ClockHandover asks, which is a controller restarted after the first fell silent. Refused,
//   it is not answered: the followed controller's own answer is the one the HAL is to get. In
//   lockstep, once the followed controller has missed a step the HAL gave up on
//   (msg::MissedStep), it is answered as a rejected wrench of the followed stream is, so that a
//   controller swapped in keeps the HAL stepping.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "omni/allocator/allocation_model.hpp"
#include "omni/allocator/allocator.hpp"
#include "omni/allocator/wrench_check.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/actuator_command.hpp"
#include "omni/msg/allocator_status.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/msg/source_follower.hpp"
#include "omni/msg/stamp_order.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator {

// Builds one allocator over the pipeline's model (which it may keep a reference to).
using AllocatorMaker = std::function<std::unique_ptr<Allocator>(const AllocationModel&)>;

struct PipelineOptions {
  std::string allocator = "pseudo_inverse";
  double blend_window_s = 0.05;
  // Allocators beside the registry's, swappable by their name like them (a method under
  // evaluation; the tests' faulty one).
  std::vector<AllocatorMaker> extra_allocators = {};
  // Answer a wrench from a controller not followed (above).
  bool lockstep = false;
};

class AllocatorPipeline {
 public:
  static constexpr int kHoldRejected = 50;
  static constexpr std::string_view kFallbackAllocator = "pseudo_inverse";
  // A controller's source taken over (msg::ClockHandover): as the estimator takes a new HAL's imu.
  static constexpr std::uint32_t kSourceTakeoverWrenches = 20;
  static constexpr std::uint64_t kSourceTakeoverSpanNs = 250'000'000;

  // Throws std::invalid_argument naming the allocator and the known ones for an unknown name,
  // or for a blend window outside [0, 1] s.
  explicit AllocatorPipeline(const model::VehicleSpec& vehicle, PipelineOptions options = {});

  struct Output {
    msg::ActuatorCommand command;
    msg::AllocatorStatus status;
    const char* rejected_because = nullptr;   // set when this wrench was rejected
    const char* fell_back_because = nullptr;  // set when this wrench forced a mode fallback
    const char* faulty_answer = nullptr;      // set when an allocator's answer was not finite
    bool answer = true;  // false: publish nothing for this wrench (the bound above)
    // From a controller not followed: refused, and in real time not answered.
    bool other_source = false;
    // The wrench was the one before said again (msg::same_sample, a lockstep step the HAL said
    // again): everything above is the first answer, unchanged, and nothing was run or counted.
    bool repeat = false;
  };
  const Output& on_wrench(const msg::WrenchSetpoint& wrench);

  // The judge of a CMD_SET_ALLOCATOR for runtime::answer_command: ACK_ACCEPTED, or
  // ACK_REJECTED with the reason (unknown name with the known list, a mode the allocator
  // cannot serve, a blend still running). `reason` stays valid until the next call.
  std::uint8_t request_swap(std::string_view name, const char*& reason);

  std::string_view active_allocator() const;
  // A name request_swap can swap to (one refused for it is a bad request, not a bad moment).
  bool has_allocator(std::string_view name) const { return index_of(name) >= 0; }
  bool blending() const { return blending_; }
  std::uint64_t rejected() const { return rejected_; }
  // Wrenches refused as another controller's, within rejected().
  std::uint64_t other_source() const { return other_source_; }
  std::uint32_t followed_source() const { return source_.source_id(); }
  std::uint32_t refused_source() const { return source_.refused_source_id(); }
  std::uint64_t faulty_answers() const { return faulty_answers_; }
  std::uint64_t repeats() const { return heard_.repeats(); }
  const AllocationModel& model() const { return model_; }

 private:
  int index_of(std::string_view name) const;
  void begin_blend_to(int index, bool rotors_running);
  // `out` cleared of the last wrench's flags and headed as this one's answer.
  void begin_answer(Output& out, const msg::WrenchSetpoint& w);
  void answer_rejected(Output& out, const char* reason);
  const Output& answer_other_source(const msg::WrenchSetpoint& w);
  void forget_good_answer();
  void blend(std::uint64_t stamp_ns);
  // active_faulty: the active allocator failed (else the one being blended out did).
  void hold_after_fault(bool active_faulty);
  void fill_outputs(Output& out, const model::WrenchVector& demand, bool armed,
                    std::uint64_t solve_ns);

  AllocationModel model_;
  WrenchCheck check_;
  std::vector<std::unique_ptr<Allocator>> allocators_;
  int active_ = 0;
  int pending_ = -1;
  int previous_ = -1;
  bool blending_ = false;
  std::uint64_t blend_window_ns_;
  std::uint64_t blend_start_ns_ = 0;

  std::uint8_t last_mode_ = 0;  // CONTROL_MODE_OMNI until a wrench says otherwise
  std::uint32_t clock_id_ = 0;
  bool lockstep_;
  msg::SourceFollower source_{kSourceTakeoverWrenches, kSourceTakeoverSpanNs};
  std::uint64_t other_source_ = 0;
  std::uint64_t last_stamp_ns_ = 0;
  msg::StampOrder order_{/*equal_allowed=*/true};
  bool last_armed_ = false;
  int rejected_in_a_row_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t faulty_answers_ = 0;
  std::uint64_t seq_ = 0;
  msg::RepeatFilter heard_;

  RotorSetpoints rotors_;
  RotorSetpoints old_rotors_;
  RotorSetpoints good_rotors_;  // the last armed answer that was finite
  std::string reason_;
  std::string fault_;
  Output out_{};
  Output other_out_{};
};

}  // namespace omni::allocator

#endif
