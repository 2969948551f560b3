// A lower bound on the response any schedule of a fleet could give the requests of a
// run, to measure the fleet's policies against (`chop run` prints it last).
//
// The relaxation:
//  - each request starts the moment it arrives, on whichever robot that can do it has the
//    shortest plan for it, the robot as it started the morning (what it can do, free
//    hands) but standing at any place a robot can start a request from: where a robot
//    starts the morning, or any place some request's plan takes a robot to (a robot may
//    be called away there at an action boundary); in the world as it was when the
//    request arrived. This is p, the request's shortest time;
//  - and the k robots work as one machine k times as fast, always on the request with the
//    shortest remaining time (preemptive SRPT, optimal for the total response on one
//    machine), which no k robots can beat.
// The total response of any schedule is at least both the sum of the p's and that
// machine's total; the bound is the larger. Per category the bound is the sum of the
// category's p's. It holds for any schedule in which robots move only to serve requests
// and a request's plan depends on the world only through where its robot stands and
// what the request's own events change (true of examples/carehome and of
// bench/fleet_bench's mornings: no request moves what another needs); a failure only
// lengthens a schedule, so the bound holds with failures too.
#pragma once

#include <string>
#include <vector>

#include "exec/clairvoyant.h"
#include "exec/fleet.h"
#include "exec/simulation.h"

namespace chop::exec {

struct FleetBound {
  std::string method;                    // the relaxation, for people
  double total = 0.0;                    // lower bound on the total response
  std::vector<YardstickFigure> figures;  // the total first, then each category by rank
  std::vector<double> shortest;          // per request (by id): p, or -1 when no robot can do it
  double sum_shortest = 0.0, srpt = 0.0; // the two bounds whose larger is `total`
};

// `run` must have been simulated with record_worlds (its arrival_worlds). Requests no
// robot can do from any place (impossible in every schedule) count nothing.
FleetBound fleet_bound(const lang::Model& model, const logic::FunctionTable& functions, const Roster& roster, const SimResult& run,
                       const Durations* durations, const search::SearchLimits& limits);

}  // namespace chop::exec
