// flowlayer DEM — System's force pass (System::compute_forces) and the opening kick and drift.
//
// One parallel region per pass: each thread runs the pair kernels of its rows into its buffer;
// then, per chunk of particles taken by whichever thread is free once the kernels the chunk
// depends on are done (detail::ForceSchedule), the buffers are reduced in a fixed order
// (detail::ThreadBuffers), the wall contacts added (each wall tested only against the particles
// in its reach, detail::WallReach and detail::WallContacts), and the closing half kick and, with
// drift, the next step's opening half kick and drift applied (detail::Drift). The stiffest
// contact of the pass is noted afterwards (detail::StiffestContacts).
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>

namespace fl::dem {

bool System::compute_forces(bool kick, bool drift) {
  const int nthreads = active_threads();
  prepare_pass(nthreads);
  const detail::PairRows rows = pair_inputs();
  const detail::PairKernel kernel = detail::select_pair_kernel(
      cfg_.law, cfg_.domain.periodic[0] || cfg_.domain.periodic[1] || cfg_.domain.periodic[2], simd_allowed());
  const detail::WallInputs wall_in = wall_inputs();
  const detail::Drift drift_one = detail::make_drift(p_, cfg_, nlist_, dt_);
  const std::uint64_t pass = schedule_.begin_pass();
  std::size_t pair_contacts = 0, wall_contacts = 0;
  int moved = 0;
#pragma omp parallel num_threads(nthreads) reduction(+ : pair_contacts, wall_contacts) reduction(| : moved)
  {
    detail::ForceSchedule::Claimer claimer(schedule_, pass, nthreads);
    pair_contacts += run_kernels(kernel, rows, nthreads, claimer);
    detail::WallContacts wall_pass(wall_in, stiffest_.wall(static_cast<std::size_t>(omp_get_thread_num())));
    std::size_t ck = 0;
    while (claimer.next(ck)) moved |= pass_chunk(ck, nthreads, wall_pass, drift_one, kick, drift);
    wall_contacts += wall_pass.contacts();
  }
  buffers_.end_pass(nthreads);
  stats_.pair_contacts = pair_contacts;
  stats_.wall_contacts = wall_contacts;
  stiffest_.note_pass(nthreads, dt_, time_, p_.id.data(), resolution_);
  return moved != 0 || (drift && !drift_one.list_ok);
}

void System::prepare_pass(int nthreads) {
  const std::size_t n = p_.size();
  const std::size_t npairs = nlist_.pair_count();
  if (pair_touch_.size() != npairs) pair_touch_.assign(npairs, 1);
  if (stale_.wall_reach) {
    wall_reach_.update(walls_, p_.position.data(), p_.radius.data(), n, nlist_.skin(), wall_slots_, active_threads());
    stale_.wall_reach = false;
  }
  if (stale_.pair_geometry || stale_.work_split || !schedule_.fits(n, nthreads)) {
    schedule_.update(nlist_, p_, cfg_.domain, nthreads);
    stale_.work_split = false;
  }
  if (stale_.pair_geometry || pair_geom_.size() != npairs) {
    detail::compute_pair_geometry(nlist_, p_, active_threads(), pair_geom_);
    stale_.pair_geometry = false;
  }
  buffers_.begin_pass(nthreads, n);
  stiffest_.begin_pass(nthreads);
}

detail::PairRows System::pair_inputs() {
  return detail::PairRows{p_.size(),
                          nlist_.pair_i().data(),
                          nlist_.pair_j().data(),
                          nlist_.offsets().data(),
                          cfg_.domain,
                          dt_,
                          p_.position.data(),
                          p_.velocity.data(),
                          p_.angular_velocity.data(),
                          p_.radius.data(),
                          p_.material.data(),
                          pair_constants_.data(),
                          materials_.size(),
                          pair_geom_.data(),
                          pair_state_.data(),
                          pair_touch_.data()};
}

detail::WallInputs System::wall_inputs() {
  const ContactLaw& law = cfg_.law;
  detail::WallInputs in{};
  in.walls = walls_.data();
  in.nwalls = static_cast<int>(walls_.size());
  in.slot_pool = wall_slots_.pool();
  in.slot_block = wall_slots_.blocks();
  in.mask = wall_reach_.mask.data();
  in.always = wall_reach_.always;
  in.cand = wall_reach_.candidates.data();
  in.cand_end = in.cand + wall_reach_.candidates.size();
  in.x = p_.position.data();
  in.v = p_.velocity.data();
  in.w = p_.angular_velocity.data();
  in.rad = p_.radius.data();
  in.mass = p_.mass.data();
  in.inert = p_.inertia.data();
  in.mat = p_.material.data();
  in.pc = pair_constants_.data();
  in.nm = materials_.size();
  in.law = law;
  in.dt = dt_;
  in.scalar_law = detail::select_wall_law(law);
  in.batched = detail::use_vector_wall_law(law, simd_allowed());
  in.lanes_law = detail::parity_law(law) ? simd::Law::Epsd2 : simd::Law::Paper;
  in.force = p_.force.data();
  in.torque = p_.torque.data();
  return in;
}

std::size_t System::run_kernels(detail::PairKernel kernel, const detail::PairRows& rows, int nthreads,
                                detail::ForceSchedule::Claimer& claimer) {
  // The kernels of rows split t = tid, tid + team, ...: one each when the team has the threads
  // asked for; all of them, in turn, in a smaller team (a call from inside another parallel
  // region, a thread limit) — the same rows, buffers and bits either way.
  const auto tid = static_cast<std::size_t>(omp_get_thread_num());
  const auto team = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t* split = schedule_.split();
  std::size_t contacts = 0;
  for (std::size_t vt = tid; vt < static_cast<std::size_t>(nthreads); vt += team) {
    const detail::KernelResult r = kernel(rows, cfg_.law, split[vt], split[vt + 1], buffers_.buffer(vt));
    contacts += r.contacts;
    stiffest_.pair(vt) = r.stiff;
    claimer.kernel_done(vt);
  }
  return contacts;
}

int System::pass_chunk(std::size_t ck, int nthreads, detail::WallContacts& wall_pass, const detail::Drift& drift_one,
                       bool kick, bool drift) {
  const std::size_t i0 = ck * schedule_.chunk_size(), i1 = std::min(p_.size(), i0 + schedule_.chunk_size());
  // 1. The buffers' sums (per particle in thread order), zeroed for the next pass's kernels.
  buffers_.reduce(i0, i1, nthreads, schedule_.split(), schedule_.reach(), p_.force.data(), p_.torque.data());
  // 2. The wall contacts, added after the pair sums.
  wall_pass.chunk(i0, i1);
  // 3. The closing half kick and, with drift, the next step's opening half kick and drift.
  int moved = 0;
  if (kick && drift) {
    for (std::size_t i = i0; i < i1; ++i) moved |= drift_one.kick_kick_drift(i);
  } else if (kick) {
    for (std::size_t i = i0; i < i1; ++i) drift_one.kick(i);
  }
  return moved;
}

bool System::kick_drift() {
  const detail::Drift drift_one = detail::make_drift(p_, cfg_, nlist_, dt_);
  const auto ni = static_cast<std::int64_t>(p_.size());
  int moved = 0;
#pragma omp parallel for num_threads(active_threads()) schedule(static) reduction(| : moved)
  for (std::int64_t ii = 0; ii < ni; ++ii) moved |= drift_one(static_cast<std::size_t>(ii));
  return moved != 0 || !drift_one.list_ok;
}

}  // namespace fl::dem
