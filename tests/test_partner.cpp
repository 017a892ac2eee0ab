// The follower in the co-simulation, standing with the robot: palm contacts obey Newton's
// third law through the robot's wrist F/T sensors, and both bodies balance their weight.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "duet/constants.h"
#include "duet/coupling/simulation.h"
#include "duet/experiments/config.h"
#include "duet/experiments/trial.h"
#include "duet/robot/open_posture.h"

namespace {

using namespace duet;
using robot::ReemcNames;

coupling::SimulationParams withPartner() {
  coupling::SimulationParams p;
  coupling::PartnerParams partner;
  partner.pattern = coupling::followerBoxStep();
  p.partner = partner;
  return p;
}

struct Standing {
  explicit Standing(coupling::SimulationParams p = withPartner())
      : sim(robot::RobotModel::load(robot::defaultRobotUrdf()), p) {
    std::vector<double> q(30, 0.0);
    for (int side = 0; side < 2; ++side) {
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][2])] = -0.3;
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][3])] = 0.6;
      q[sim.robot().jointIndex(ReemcNames::leg_joints[side][4])] = -0.3;
    }
    robot::OpenPostureParams posture;
    posture.pelvis_height_m = 0.80;
    q = robot::solveOpenPosture(sim.robot(), posture, q);
    sim.placeStanding(q);
  }
  void run(double seconds, const std::function<void()>& each = {}) {
    const long ticks = std::lround(seconds / sim.params().control_period_s);
    for (long k = 0; k < ticks; ++k)
      sim.advance([&](const robot::RobotSensors& s) {
        last = s;
        if (each) each();
      });
  }
  coupling::CoSimulation sim;
  robot::RobotSensors last;
};

SimTK::Vec3 groundForce(const coupling::CoSimulation& sim, int box) {
  return sim.ground().calcBoxWrenchInGround(sim.getState(), box)[1];
}

TEST(Partner, StandsInTheOpenPositionWithBalancedForces) {
  Standing w;
  const auto* h = w.sim.partner();
  ASSERT_NE(h, nullptr);
  const double z0 = h->findSegmentTransform(w.sim.getState(), "pelvis").p()[2];
  w.run(3.0);
  // Average over the last second (the bodies are at rest then, so inertia is negligible).
  SimTK::Vec3 ft_G[2] = {SimTK::Vec3(0), SimTK::Vec3(0)}, hand_on_human[2] = {SimTK::Vec3(0), SimTK::Vec3(0)};
  SimTK::Vec3 human_ground(0), robot_ground(0);
  int n = 0;
  w.run(1.0, [&] {
    const SimTK::State& s = w.sim.getState();
    const auto hands = h->calcHandReadings(s);
    for (int side = 0; side < 2; ++side) {
      const SimTK::Rotation R_GS = w.sim.robot().findLinkTransformInGround(s, ReemcNames::wrist_ft[side]).R();
      ft_G[side] += R_GS * w.last.wrist[side].external_S[1];
      hand_on_human[side] += hands[std::size_t(side)].f_on_human_G;
    }
    for (int side = 0; side < 2; ++side) {
      human_ground += groundForce(w.sim, h->soleBox(side));
      robot_ground += groundForce(w.sim, w.sim.soleBox(side));
    }
    ++n;
  });
 const SimTK::State& s = w.sim.getState();
  w.sim.system().realize(s, SimTK::Stage::Velocity);
  std::cout << "pelvis z " << z0 << " -> " << h->findSegmentTransform(s, "pelvis").p()[2] << "\n";
  for (int side = 0; side < 2; ++side)
    std::cout << "robot wrist " << side << " " << ft_G[side] / n << "  human hand on robot palm "
              << -hand_on_human[1 - side] / n << "\n";
  std::cout << "human ground " << human_ground / n << " weight " << h->mass() * kGravity << "\n";
  std::cout << "robot ground " << robot_ground / n << " weight " << w.sim.robot().built().mass * kGravity << "\n";
  EXPECT_NEAR(h->findSegmentTransform(s, "pelvis").p()[2], z0, 0.01);
  // Newton's third law: the robot's right wrist (side 1) carries the follower's left hand (0).
  for (int side = 0; side < 2; ++side) {
    const SimTK::Vec3 on_robot = -hand_on_human[1 - side] / n;
    EXPECT_LT((ft_G[side] / n - on_robot).norm(), 0.01 * on_robot.norm() + 1e-6);
  }
  const SimTK::Vec3 hands_total = (hand_on_human[0] + hand_on_human[1]) / n;
  const double human_weight = h->mass() * kGravity, robot_weight = w.sim.robot().built().mass * kGravity;
  EXPECT_NEAR(human_ground[2] / n + hands_total[2], human_weight, 0.01 * human_weight);
  EXPECT_NEAR(robot_ground[2] / n, robot_weight + hands_total[2], 0.01 * robot_weight);
  EXPECT_GT(hands_total[2], 0.5);  // N: the hands rest on the robot's
}

// The follower standing in the hold at the 2 ms control period as with a 1 ms step (two
// substeps): its COM within 0.1 mm after 1.5 s (measured 0.012 mm), and no period-2 chatter,
// the lumbar torques' tick-to-tick change under 0.1 N m rms (measured 3e-4 at both steps).
// With the robot's sole damping of 1e3 N s/m per corner the body's lower half, yawing about
// its feet with the trunk free on the lumbar joints, had c h / I above the explicit limit of 2:
// the lumbar torques alternated every tick (8.9 N m rms) and the COM moved 0.3 mm, which the
// test also asserts so that it can tell the two apart.
struct Hold {
  double com_x = 0;
  double lumbar_chatter_N_m = 0;  // rms tick-to-tick change of the three lumbar torques
};

Hold holdStill(int substeps, double feet_tangential_damping) {
  coupling::SimulationParams p = withPartner();
  p.substeps = substeps;
  p.partner->feet_ground.tangential_damping_N_s_per_m = feet_tangential_damping;
  Standing w(p);
  const auto* h = w.sim.partner();
  std::vector<double> last(3, 0.0);
  double sum = 0;
  int n = 0;
  w.run(1.0);
  w.run(0.5, [&] {
    const std::vector<double>& tau = h->jointTorques();
    for (int j = 0; j < 3; ++j) {
      if (n > 0) sum += (tau[j] - last[j]) * (tau[j] - last[j]);
      last[j] = tau[j];
    }
    ++n;
  });
  w.sim.system().realize(w.sim.getState(), SimTK::Stage::Position);
  return {h->calcCom(w.sim.getState())[0], std::sqrt(sum / (3.0 * (n - 1)))};
}

TEST(Partner, HoldsStillAtTheControlPeriodAsAtAFinerStep) {
  const double damping = coupling::PartnerParams{}.feet_ground.tangential_damping_N_s_per_m;
  const Hold coarse = holdStill(1, damping), fine = holdStill(2, damping);
  const Hold robot_law = holdStill(1, coupling::GroundContactParams{}.tangential_damping_N_s_per_m);
  std::cout << "COM x " << coarse.com_x << " / " << fine.com_x << " m (robot's damping "
            << robot_law.com_x << "), lumbar chatter " << coarse.lumbar_chatter_N_m << " / "
            << fine.lumbar_chatter_N_m << " N m (robot's damping " << robot_law.lumbar_chatter_N_m << ")\n";
  EXPECT_NEAR(coarse.com_x, fine.com_x, 1e-4);
  EXPECT_LT(coarse.lumbar_chatter_N_m, 0.1);
  EXPECT_LT(fine.lumbar_chatter_N_m, 0.1);
  EXPECT_GT(robot_law.lumbar_chatter_N_m, 1.0);
  EXPECT_GT(std::abs(robot_law.com_x - fine.com_x), 1e-4);
}

// The pelvis-tilt reflex in the coupled simulation: the standing follower is set rolling as
// one piece about its left sole's outer edge (0.3 rad/s, its right foot lifting), as a
// follower rolled on its stance sole in a protocol fall. With the reflex the ankles and hips
// turn it back; without it the legs hold their shape and only gravity and the hands act.
struct Roll {
  double peak_rad = 0, end_rad = 0;  // pelvis tilt: largest over 1.5 s, and at the end
};

Roll rollAboutTheLeftSole(double tilt_gain) {
  coupling::SimulationParams p = withPartner();
  p.partner->follower.pelvis_tilt_gain = tilt_gain;
  Standing w(p);
  const auto* h = w.sim.partner();
  SimTK::State& s = w.sim.updState();
  w.sim.system().realize(s, SimTK::Stage::Position);
  // The pivot: the left sole's lowest corner furthest to the follower's left (-y W).
  const std::vector<SimTK::Vec3> corners = w.sim.ground().findBoxCornersInGround(s, h->soleBox(0));
  SimTK::Vec3 edge = corners[0];
  for (const SimTK::Vec3& c : corners)
    if (c[1] < edge[1] - 1e-9 || (c[1] < edge[1] + 1e-9 && c[2] < edge[2])) edge = c;
  const auto& root = w.sim.matter().getMobilizedBody(h->root());
  const SimTK::Vec3 omega(0.3, 0, 0);  // rad/s about +x W: the top moves to the follower's left
  root.setUToFitVelocity(s, SimTK::SpatialVec(omega, omega % (root.getBodyOriginLocation(s) - edge)));
  Roll r;
  auto tilt = [&] {
    w.sim.system().realize(w.sim.getState(), SimTK::Stage::Position);
    return std::acos(std::clamp(h->findSegmentTransform(w.sim.getState(), "pelvis").z()[2], -1.0, 1.0));
  };
  w.run(1.5, [&] { r.peak_rad = std::max(r.peak_rad, tilt()); });
  r.end_rad = tilt();
  return r;
}

TEST(Partner, TurnsItsPelvisBackUprightAfterARoll) {
  const double gain = coupling::PartnerParams{}.follower.pelvis_tilt_gain;
  ASSERT_GT(gain, 0);
  const Roll with = rollAboutTheLeftSole(gain), without = rollAboutTheLeftSole(0);
  std::cout << "pelvis tilt peak / end: reflex " << with.peak_rad << " / " << with.end_rad << " rad, none "
            << without.peak_rad << " / " << without.end_rad << " rad\n";
  // Measured: peak 0.020 against 0.036 rad; after 1.5 s 0.0005 against 0.013 rad (without the
  // reflex the body stays on its sole's edge). Margins: half the measured differences or more.
  EXPECT_LT(with.peak_rad, 0.77 * without.peak_rad);
  EXPECT_LT(with.end_rad, 0.1 * without.end_rad);
  EXPECT_GT(without.end_rad, 0.005);
}

}  // namespace

namespace {

// Issue 5's NS criterion in the coupled simulation: the follower, seeing the robot (NS gives
// its touch nothing to feel), answers the 30 steps of a 30-s trial with the right foot and
// direction, within the visual reaction time plus 0.3 s, without falling or stepping on the
// robot's feet.
TEST(Partner, FollowsTheBoxStepWithNoSignal) {
  experiments::TrialParams p = experiments::defaultTrialParams();
  ASSERT_TRUE(p.with_partner);
  p.leading->signals = robot::SignalSet::parse("NS");
  const auto r = experiments::runTrial(robot::RobotModel::load(robot::defaultRobotUrdf()), p);
  ASSERT_TRUE(r.follower.present);
  EXPECT_FALSE(r.follower.fell);
  EXPECT_FALSE(r.fell);
  EXPECT_FALSE(r.safety_stop);
  EXPECT_EQ(r.robot_steps, 30);
  int right = 0;
  for (int c : r.follower.correct) right += c;
  EXPECT_GE(right, 28);
  const double visual_rt = p.partner.follower.perception.feet.delay_s;
  EXPECT_GT(r.follower.mean_lag_s, 0.0);  // seen, so after the robot
  EXPECT_LE(r.follower.mean_lag_s, visual_rt + 0.3);
  EXPECT_GT(r.follower.min_feet_distance_m, 0.0);
}

}  // namespace

namespace {

double peakWristForce(const std::string& signals, const std::string& key, const std::string& value) {
  experiments::TrialParams p = experiments::defaultTrialParams();
  p.leading->signals = robot::SignalSet::parse(signals);
  experiments::applySetting(p, "trial.duration_s", "8");
  if (!key.empty()) experiments::applySetting(p, key, value);
  const auto r = experiments::runTrial(robot::RobotModel::load(robot::defaultRobotUrdf()), p);
  EXPECT_FALSE(r.follower.fell) << signals << " " << key << "=" << value;
  return std::max(r.hand[0].peak_force_N, r.hand[1].peak_force_N);
}

// Issue 6's physics sanity with the follower holding the hands: the interaction force grows
// with f^d (HW) and delta^d (HD), and the trial without a cue has the lowest. Measured in these
// 8-s trials: NS 19.4 N, HW 23.9 / 26.8 N, HD 24.3 / 25.9 N. Before the wrist F/T was tared
// under the hold, the hold alone exceeded eps_F, the arm yielded and HD's peak did not grow
// (19.0 N at 1 cm, 17.0 N at 8 cm).
TEST(Partner, InteractionForceGrowsWithTheCue) {
  const double ns = peakWristForce("NS", "", "");
  const double hw_small = peakWristForce("HW", "signal.f_d", "0.5"), hw_large = peakWristForce("HW", "signal.f_d", "2.5");
  const double hd_small = peakWristForce("HD", "signal.delta_d", "0.01"), hd_large = peakWristForce("HD", "signal.delta_d", "0.08");
  std::cout << "peak wrist force NS " << ns << ", HW 0.5/2.5 N " << hw_small << "/" << hw_large << ", HD 1/8 cm "
            << hd_small << "/" << hd_large << " N\n";
  // The runs are deterministic; the margins are half the measured growth, so the sign holds
  // against small changes elsewhere in the model.
  EXPECT_GT(hw_large, hw_small + 1.4);  // N
  EXPECT_GT(hd_large, hd_small + 0.8);  // N
  EXPECT_LT(ns, hw_small);
  EXPECT_LT(ns, hd_small);
}

}  // namespace

namespace {

experiments::TrialResult runTrial(const std::string& signals,
                                const std::vector<std::pair<std::string, std::string>>& settings) {
  experiments::TrialParams p = experiments::defaultTrialParams();
  p.leading->signals = robot::SignalSet::parse(signals);
  for (const auto& [k, v] : settings) experiments::applySetting(p, k, v);
  return experiments::runTrial(robot::RobotModel::load(robot::defaultRobotUrdf()), p);
}

int rightSteps(const experiments::TrialResult& r) {
  int n = 0;
  for (int c : r.follower.correct) n += c;
  return n;
}

// With TR+SC the torso turns 0.5 s and a spoken count before the robot steps. The follower
// takes the turn as evidence of which step, waits for the step itself, and ties the weight
// shift and foot it then sees to that robot step, not the next one (it used to step early on
// the turn, take the same robot step's weight shift for the next cue, run a step ahead and
// fall in 4 of 22 participants' TR+SC trials).
TEST(Partner, StepsWithTheRobotAfterATorsoTurnAndACount) {
  const auto r = runTrial("TR+SC", {});
  ASSERT_TRUE(r.follower.present);
  EXPECT_FALSE(r.follower.fell);
  // One reading misread may still mislead one step (docs/follower.md: 16 % of first readings
  // have the wrong sign); running a step ahead would make every later step wrong.
  EXPECT_LE(r.follower.wrong_steps, 1);
  EXPECT_EQ(r.follower.missed_steps, 0);
  EXPECT_GE(rightSteps(r), r.robot_steps - 2);  // the last may be under way at the end
  EXPECT_GT(r.follower.mean_lag_s, 0.0);  // with the robot's step, not ahead of it
  EXPECT_GT(r.follower.min_feet_distance_m, 0.0);
}

// A protocol participant's body and experience (seed 1, participant 10) in an SC trial whose
// follower mishears a count: at trial seed 1001030, without sight, it takes box step 6 at
// 14.46 s while the robot takes step 5 (posterior 0.37: the count against the pattern). With
// its eyes open the robot's foot, seen moving, outweighs the misheard count: no wrong step.
// (Before each reading had its own seed, the mishearing fell at seed 1001022; before the foot
// percepts were tied to the robot step by the landings seen, a misheard count decided: two
// wrong steps, then a fall.)
TEST(Partner, AMisheardCountIsOverruledByTheRobotsFoot) {
  const std::vector<std::pair<std::string, std::string>> participant{
      {"human.height_m", "1.78259967"}, {"human.mass_kg", "77.5024358"}, {"human.sex", "male"},
      {"human.dance_experience", "4"}, {"trial.seed", "1001030"}};
  const auto r = runTrial("SC", participant);
  ASSERT_TRUE(r.follower.present);
  EXPECT_FALSE(r.follower.fell);
  EXPECT_EQ(r.follower.wrong_steps, 0);
  EXPECT_GE(rightSteps(r), r.robot_steps - 1);
  EXPECT_GT(r.follower.min_feet_distance_m, 0.0);

  // The counterfactual: the same trial without sight of the robot's foot. The count then
  // decides alone, so the misheard one makes a wrong step (or a fall): this fails if the
  // mishearing did not happen. The control: the same follower without sight on another seed,
  // whose counts are all heard right, steps right, so blindness alone does not make the step.
  auto unseen = participant;
  unseen.push_back({"human.visual", "off"});
  const auto h = runTrial("SC", unseen);
  EXPECT_TRUE(h.follower.fell || h.follower.wrong_steps > 0);
  auto control = unseen;
  for (auto& [key, value] : control)
    if (key == "trial.seed") value = "1001023";
  const auto c = runTrial("SC", control);
  EXPECT_FALSE(c.follower.fell);
  EXPECT_EQ(c.follower.wrong_steps, 0);
}

}  // namespace

namespace {

// The follower deliberates (human.deliberation, docs/follower.md): from the percept of the
// leader's timing (go) it starts once the best foot's posterior reaches a bound that falls
// from 1 to 0.5 over its slack, the leader's step period less its own step's duration. In SD
// (a sentence before each step: the robot's steps are 1.9 s apart, the follower's take 0.95 s)
// the slack is long and the words are strong evidence; in NS (1 s apart) the slack is 0.05 s
// and the evidence is the robot's body. The end points: no decision waits longer than the
// slack after go unless it was still finishing its last step (then the bound has collapsed and
// it starts on standing); the ablation starts on go. Its effect: deliberating, the follower
// starts with at least the belief of the ablated one, and later.
struct Deliberation {
  double mean_posterior = 0, mean_hesitation_s = 0, max_excess_s = -1;
  int decisions = 0;
};

Deliberation measureDeliberation(const experiments::TrialResult& r, double own_step_s, double double_support_s) {
  std::vector<double> robot_landings, own_landings;
  for (const auto& e : r.events)
    if (e.kind == experiments::EventKind::Landing)
      (e.actor == experiments::Actor::Robot ? robot_landings : own_landings).push_back(e.t);
  double period = 0;  // the longest the leader took for a step
  for (std::size_t i = 1; i < robot_landings.size(); ++i) period = std::max(period, robot_landings[i] - robot_landings[i - 1]);
  const double slack = std::max(0.0, period - own_step_s);
  Deliberation d;
  for (const auto& e : r.events) {
    if (e.actor != experiments::Actor::Human || e.kind != experiments::EventKind::Decision) continue;
    const double hesitation = e.t - e.go_t;
    double standing = -1e9;  // when its previous step ended
    for (double t : own_landings)
      if (t + double_support_s <= e.t + 1e-9) standing = t + double_support_s;
    d.max_excess_s = std::max(d.max_excess_s, std::min(hesitation - slack, e.t - standing));
    d.mean_posterior += e.confidence, d.mean_hesitation_s += hesitation, ++d.decisions;
  }
  if (d.decisions) d.mean_posterior /= d.decisions, d.mean_hesitation_s /= d.decisions;
  return d;
}

TEST(Partner, TheFollowerDeliberatesWithinTheLeadersRhythm) {
  const human::BalanceParams b;
  const double own_step = b.weight_shift_s + b.swing_s + b.double_support_s;
  for (const char* signals : {"SD", "NS"}) {
    const auto on = runTrial(signals, {}), off = runTrial(signals, {{"human.deliberation", "off"}});
    for (const auto* r : {&on, &off}) {
      ASSERT_TRUE(r->follower.present);
      EXPECT_FALSE(r->follower.fell) << signals;
    }
    const Deliberation d = measureDeliberation(on, own_step, b.double_support_s);
    const Deliberation a = measureDeliberation(off, own_step, b.double_support_s);
    std::cout << signals << ": deliberating, posterior at the decision " << d.mean_posterior << ", hesitation "
              << d.mean_hesitation_s << " s, latest beyond the slack " << d.max_excess_s << " s; ablated "
              << a.mean_posterior << ", " << a.mean_hesitation_s << " s\n";
    ASSERT_GT(d.decisions, 5);
    // Two ticks (4 ms): go is the percept's arrival, the bound is checked at the next tick.
    EXPECT_LE(d.max_excess_s, 4e-3) << signals;
    EXPECT_GE(d.mean_posterior, a.mean_posterior) << signals;
    EXPECT_GT(d.mean_hesitation_s, a.mean_hesitation_s) << signals;
  }
}

}  // namespace

namespace {

// The follower feels the hand cue (the hands' spacing changing) through touch: in an HW trial
// some of its steps start from that percept, and with its haptic channel off (the ablation)
// none do and its lag is NS's (sight alone; 0.03 s is a quarter of the touch-to-vision
// reaction-time difference, the most the robot's schedule could explain). Whether touch makes
// HW faster or slower than NS is a result, not asserted: measured in these 30-s trials, HW
// 0.390 s, NS 0.399 s, HW without touch 0.396 s; 12 of HW's 25 decisions by touch.
int hapticDecisions(const experiments::TrialResult& r) {
  int n = 0;
  for (const auto& e : r.events)
    n += e.kind == experiments::EventKind::Decision && duet::human::isHaptic(e.channel);
  return n;
}

TEST(Partner, AHandCueIsFeltAndTheAblationRemovesIt) {
  ASSERT_TRUE(coupling::PartnerParams{}.haptic);  // touch on by default
  const auto hw = runTrial("HW", {});
  const auto ns = runTrial("NS", {});
  const auto numb = runTrial("HW", {{"human.haptic", "off"}});
  // Wrong steps are a result, not asserted (this HW trial makes one after a misread cue and
  // ends on a safety stop: docs/follower.md); the follower must not fall.
  for (const auto* r : {&hw, &ns, &numb}) {
    ASSERT_TRUE(r->follower.present);
    EXPECT_FALSE(r->follower.fell);
  }
  std::cout << "mean lag HW " << hw.follower.mean_lag_s << " s, NS " << ns.follower.mean_lag_s
            << " s, HW without touch " << numb.follower.mean_lag_s << " s; decisions by touch "
            << hapticDecisions(hw) << " of " << hw.follower.steps << "\n";
  EXPECT_GT(hapticDecisions(hw), 0);
  EXPECT_EQ(hapticDecisions(numb), 0);
  EXPECT_EQ(hapticDecisions(ns), 0);  // nothing to feel without a hand cue
  EXPECT_NEAR(numb.follower.mean_lag_s, ns.follower.mean_lag_s, 0.03);
}

}  // namespace

namespace {

int countEvents(const experiments::TrialResult& r, experiments::EventKind k) {
  int n = 0;
  for (const auto& e : r.events) n += e.kind == k && e.actor == experiments::Actor::Human;
  return n;
}

// Speech as words (human/speech.h): in an 8-s SD trial the follower understands the robot's
// phrases in its own frame and answers the robot's steps, each with its pattern step and foot
// (the robot may be mid-step at the end: one unanswered allowed); each committed step is
// reviewed once (at the next commit or at the trial's end), a posterior in (0, 1], in time order.
TEST(Partner, UnderstandsSpokenDescriptionsAndReviewsItsSteps) {
  const auto r = runTrial("SD", {{"trial.duration_s", "8"}});
  ASSERT_TRUE(r.follower.present);
  EXPECT_FALSE(r.follower.fell);
  EXPECT_EQ(r.follower.wrong_steps, 0);
  EXPECT_GE(rightSteps(r), r.robot_steps - 1);
  EXPECT_GT(r.robot_steps, 2);
  const int commits = countEvents(r, experiments::EventKind::Commit);
  EXPECT_GT(commits, 0);
  EXPECT_EQ(countEvents(r, experiments::EventKind::Review), commits);
  double t_prev = -1;
  for (const auto& e : r.events) {
    EXPECT_GE(e.t, t_prev);
    t_prev = e.t;
    if (e.kind != experiments::EventKind::Review) continue;
    EXPECT_GT(e.confidence, 0.0);
    EXPECT_LE(e.confidence, 1.0);
  }
}

// With the follower's hearing off (human.audio=off) it perceives no sentence, so in an HW+SC
// trial the hand cues start its steps (a sentence it did not hear used to count as the robot
// speaking first, after which hand cues started no step).
TEST(Partner, DeafToSpeechTheFollowerStepsOnHandCues) {
  const auto r = runTrial("HW+SC", {{"trial.duration_s", "8"}, {"human.audio", "off"}});
  ASSERT_TRUE(r.follower.present);
  EXPECT_FALSE(r.follower.fell);
  EXPECT_GT(r.follower.steps, 0);
  EXPECT_GT(hapticDecisions(r), 0);
  for (const auto& e : r.events)
    EXPECT_FALSE(e.kind == experiments::EventKind::Decision && e.channel == human::PerceptChannel::Audio);
}

}  // namespace
