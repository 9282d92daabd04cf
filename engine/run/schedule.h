#pragma once
// The step as a declared list of systems. Each system states what it reads and writes,
// when it is needed for a scene, and in which phase it runs. The schedule keeps only the
// needed systems; the force phase runs its systems concurrently (they write disjoint
// slots), the other phases run in order. `shatter check` prints the schedule.
//
// Phases of one step (what each waits for):
//   broadphase refreshes the contact pairs when travel requires it (reads x^n)
//   force      internal forces, joint laws, contact: read x^n, v^{n-1/2}; write own slots
//              (one parallel region: thread p of P takes part p of every force system, in
//              order, the same part every step, so its entities and their nodes stay in
//              its core's caches; the node pass is split the same way)
//   gather     waits for every force system; sums slots into nodes
//   integrate  waits for the gather; free nodes to v^{n+1/2}, x^{n+1} (the gather and the
//              integrator run as one pass over node blocks: node k's force is all it needs)
//   viscous    time.viscous = "midpoint": the damping at the central velocity, per triangle
//              that owns its nodes, added to their forces, and those nodes integrated (the
//              integrator's pass leaves them; viscous_midpoint.h)
//   constrain  after integrate (disjoint nodes); constrained nodes
//   update     after the state is advanced: topology changes (joints retired), serial
//   sample     sample steps only, after the state is complete: energy totals, sensors
#include <cstddef>
#include <string>
#include <vector>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

enum class Phase { broadphase, force, gather, integrate, viscous, constrain, update, sample };

struct System {
  const char* name;
  Phase phase;
  // The State columns it reads and writes, by their names in engine/core/state_columns.h
  // ("nodes/x"; a name ending in "/" is every column of that group). The writes are checked:
  // a system that changes a column it does not declare fails Schedule.SystemsWriteOnlyWhat-
  // TheyDeclare; so are the reads: a system whose declared writes change when every column it
  // declares neither as a read nor a write is scrambled fails Schedule.SystemsReadOnlyWhat-
  // TheyDeclare. `shatter check` prints both lists (the Model tables it reads are constant). Scratch columns derived each step and not checkpointed (contact/quiet,
  // joints/softening) are not State columns of that list.
  std::vector<const char*> reads;
  std::vector<const char*> writes;
  bool (*needed)(const Model&);
  void (*run)(const Model&, State&, const StepInfo&, Lanes);
  // Node-local systems (what node k gets depends on node k's own columns and on what earlier
  // phases wrote) also give their work on the nodes [begin, end): the schedule then runs
  // consecutive ones as one pass over blocks of nodes, each block through all of them, so a
  // node's columns are still in cache for the next system (the gather then the integrator).
  void (*nodes)(const Model&, State&, const StepInfo&, Lanes, std::size_t begin, std::size_t end) = nullptr;
  // Force systems also give one fixed part of their entities (engine/core/parts.h): the schedule
  // runs the force phase as one parallel region in which thread p takes part p of every
  // force system, the same part every step.
  void (*part)(const Model&, State&, const StepInfo&, Lanes, Part part) = nullptr;
  // A force system over entities fixed to nodes also names its entity range and an entity's
  // first node: thread p then owns the entities whose first node is in its node part (the
  // nodes are in Morton order, so these are a few hundred runs that touch almost only its
  // own nodes). Without them (contact pairs) it takes equal contiguous parts.
  Run (*entities)(const Model&) = nullptr;
  uint32_t (*first_node)(const Model&, uint32_t entity) = nullptr;
  // Under subcycling (engine/core/subcycling.h) such a system also names an entity's level: the
  // schedule then gives it, at step n, the runs of each level due at n, one call per level with
  // that level in StepInfo::level. Without it (contact pairs) every entity every step.
  uint8_t (*level)(const Model&, uint32_t entity) = nullptr;
};

// Every system this build has, in phase order (constant data).
const std::vector<System>& system_catalogue();

class Schedule {
 public:
  // `parts`: the number of threads the steps will run on (0: the current arena's); steps on
  // another number of threads take equal contiguous parts, with the same results. `lanes`:
  // how the systems with lane paths take their entities (Lanes::one: the one-entity
  // reference that tests and benchmarks compare against), the same bits either way.
  explicit Schedule(const Model& model, std::size_t parts = 0, Lanes lanes = Lanes::widest);
  // The phases a step runs, as a mask of phase_bit(Phase): all of them, or a subset (the
  // set-up's relaxation, engine/setup/prestress.h, runs no constraint, topology or sample
  // phase). A fused node pass runs those of its systems whose phase is in the mask, in order.
  static constexpr uint32_t phase_bit(Phase p) { return 1u << static_cast<unsigned>(p); }
  static constexpr uint32_t kEveryPhase = 0xffu;
  void step(const Model& model, State& state, const StepInfo& info, uint32_t phases = kEveryPhase) const;
  const std::vector<const System*>& systems() const { return active_; }
  std::string describe() const;

 private:
  std::vector<const System*> active_;
  std::vector<const System*> force_;
  std::size_t parts_ = 1;
  Lanes lanes_ = Lanes::widest;
  std::vector<std::vector<std::vector<Run>>> runs_;  // [force system][part]: its owned runs
  // Subcycling: the highest level (0: none), and per force system and per one-system pass with
  // owned runs the runs of each level ([part][level]; `all`: [level], every part's, for steps on
  // another number of threads, which part 0 then takes).
  struct LevelRuns {
    std::vector<std::vector<std::vector<Run>>> owned;
    std::vector<std::vector<Run>> all;
  };
  int levels_ = 0;
  std::vector<LevelRuns> force_levels_, pass_levels_;
  LevelRuns split_by_level(const Model& model, const System& s, const std::vector<std::vector<Run>>& owned) const;
  // System s's call on part p of `parts` at each level due at this step.
  void run_levels(const Model& model, State& state, const StepInfo& info, const System& s, const LevelRuns& r,
                  std::size_t p, std::size_t parts) const;
  static constexpr std::size_t kMaxForce = 8;         // force systems a schedule can hold
  // The phases after the force phase, in order: one system, or consecutive node-local
  // systems fused into one pass.
  std::vector<std::vector<const System*>> passes_;
  std::vector<std::vector<std::vector<Run>>> pass_runs_;  // [pass][part]: a one-system pass's owned runs (or none)
  // The entities of system s whose first node lies in each node part (empty parts without entities).
  std::vector<std::vector<Run>> owned_runs(const Model& model, const System& s, std::size_t n) const;
};

}  // namespace shatter
