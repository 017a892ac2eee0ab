#pragma once
// The follower: perception and decision (perception.h) choose the next step, the balance
// controller (balance.h) steps it with the hand forces in its COM dynamics, leg inverse
// kinematics turns the pelvis and ankle targets into leg joint commands, and the arms and
// trunk hold the open position as muscle-like joint impedances (applied by coupling/).
// Joint vectors are in HumanBody's revolute-joint order (revoluteJoints()). W frame; SI units.

#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <map>
#include <utility>
#include <string>
#include <vector>

#include "duet/human/balance.h"
#include "duet/human/body.h"
#include "duet/human/kinematics.h"
#include "duet/human/perception.h"

namespace duet::human {

/// The body's revolute joints in URDF order (29 for HumanBody).
std::vector<std::string> revoluteJoints(const HumanBody& body);
/// Whether a joint is a leg joint (hip, knee, ankle): those follow position commands.
bool isLegJoint(const std::string& name);

/// The pelvis orientation R_WP the legs are solved for: the walking yaw (rad), tilted against
/// the measured tilt of R_W_pelvis by `tilt_gain` times its angle, about its axis. 0 plans an
/// upright pelvis whatever the body does; above 0 a body rolling on its soles as one piece is
/// turned back by its ankles and hips (the standing reflexes, Horak & Nashner 1986).
Eigen::Matrix3d calcPelvisOrientationCommand(double yaw, const Eigen::Matrix3d& R_W_pelvis, double tilt_gain);

/// The posterior the best foot needs to start a step `waited_s` after the leader's timing was
/// perceived: linear from 1 (certainty) at 0 to 0.5 (chance between two feet) at `slack_s`,
/// the latest start that keeps the follower in the leader's rhythm (the leader's step period
/// less its own step's duration); 0.5 from then on, and at once when slack_s is not > 0 (no
/// time to wait, or no rhythm seen yet: NaN). A bound that collapses as the cost of time grows
/// is the optimal policy of a bounded accumulator (Drugowitsch et al. 2012, J Neurosci
/// 32:3612); the linear shape is this model's choice.
double calcDecisionBound(double waited_s, double slack_s);

/// Joint impedance of the trunk and arms (docs/parameters.md gives the sources).
struct ImpedanceParams {
  /// Shoulder flexion / elbow flexion stiffness, N m/rad (Shadmehr & Mussa-Ivaldi 1994).
  double k_shoulder = 15, k_elbow = 16, k_shoulder_elbow = 6;
  double k_shoulder_other = 15;   ///< shoulder abduction and rotation, N m/rad
  double k_pronation = 2;         ///< N m/rad
  double k_wrist = 5;             ///< N m/rad
  double k_lumbar = 300;          ///< each lumbar axis, N m/rad
  double damping_s = 0.15;        ///< joint damping = damping_s x stiffness, s
  double max_torque_lumbar = 150, max_torque_shoulder = 60, max_torque_elbow = 50,
         max_torque_forearm = 8, max_torque_wrist = 10;  ///< N m
  double gravity_compensation = 1.0;  ///< share of the segments' weight the muscles carry
};

struct FollowerParams {
  BalanceParams balance;
  PerceptionParams perception;
  ImpedanceParams impedance;
  double pelvis_drop_m = 0.04;       ///< knees bent: pelvis below its straight-leg height
  double min_foot_spacing_m = 0.10;  ///< lateral ankle distance the follower keeps
  double max_foot_spacing_m = 0.35;  ///< widest stance it steps to (about hip width + 2 steps)
  double max_stride_m = 0.30;        ///< furthest one ankle goes ahead of or behind the other
  /// Capture stepping: the landing point moves by this share of the DCM error (the body's
  /// DCM minus the plan's), at most capture_limit_m, so a pull the ankles cannot hold is
  /// answered with the step (Pratt et al. 2006, capture point).
  double capture_gain = 0.0;  ///< off by default: in 30-s trials it made falls more frequent
  double capture_limit_m = 0.10;
  double prior_exposure_steps = 0;   ///< steps danced before this trial (familiarity)
  /// Whether the follower deliberates: it starts a step once its evidence reaches the
  /// collapsing bound (calcDecisionBound). Off: it starts on the leader's timing percept
  /// whatever its evidence (the ablation).
  bool deliberate = true;
  /// The leader's step period the follower expects until it has seen two robot steps land, s:
  /// the dance's step rate (method.md: one step per second).
  double expected_step_period_s = 1.0;
  double pelvis_offset_tau_s = 0.1;  ///< low-pass of the measured pelvis-COM offset
  /// Counter-tilt of the legs' pelvis command per radian of measured pelvis tilt, rad/rad
  /// (calcPelvisOrientationCommand): people keep the pelvis upright in space with ankle and hip
  /// torques; without it the position-servoed legs keep their shape when the body rolls on a
  /// sole's edge. docs/parameters.md ("pelvis tilt gain") gives the source and the trial that
  /// set it.
  double pelvis_tilt_gain = 1.0;
  int ik_iterations = 3;
};

/// What the follower's controller reads each tick.
struct FollowerInput {
  double t = 0;
  Eigen::VectorXd q;                  ///< revolute joints, rad
  Eigen::Isometry3d X_W_pelvis = Eigen::Isometry3d::Identity();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< whole body, W
  /// Force the robot exerts on each hand (0 left, 1 right), W, N.
  std::array<Eigen::Vector3d, 2> hand_force{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  WorldCues cues;                     ///< for perception (hand_force filled from hand_force)
};

/// What a FollowerEvent reports: the follower chose a step (it starts to move), committed to
/// it (its landing point is fixed), lifted off or landed a foot, or looked back on a step it
/// took once that step's evidence was in (Review: at the next step's commit, or at finish()).
enum class FollowerEventKind { Decision, Commit, Liftoff, Landing, Review };

struct FollowerEvent {
  double t = 0;
  FollowerEventKind kind = FollowerEventKind::Decision;
  int step = -1;        ///< pattern index chosen (Decision, Commit)
  int foot = -1;        ///< 0 left, 1 right
  /// Decision, Commit: the posterior of the chosen step. Review: the posterior of the step it
  /// took, with the evidence about that step that arrived after it committed.
  double confidence = 0;
  PerceptChannel channel = PerceptChannel::None;  ///< decision: the channel whose percept triggered the step
  /// Decision: when the first percept of this step reached the decision, s (NaN: none); the
  /// follower hesitated t - first_percept_t.
  double first_percept_t = std::numeric_limits<double>::quiet_NaN();
  /// Decision: when the percept that let it start (`channel`'s) arrived, s. Before it the
  /// follower waits for the leader's timing (a torso turn tells where, not when; a hand cue
  /// waits for announced speech); from it on it deliberates: hesitation = t - go_t.
  double go_t = std::numeric_limits<double>::quiet_NaN();
  /// Commit: the posterior the committed step had when the follower decided to step (the
  /// belief it stepped with; Decision's `confidence` when it kept its choice), NaN otherwise.
  double decided_posterior = std::numeric_limits<double>::quiet_NaN();
};

struct FollowerOutput {
  Eigen::VectorXd q_c, qdot_c;        ///< leg joint commands (others: the impedance setpoint)
  std::vector<FollowerEvent> events;
  BalanceController::Output balance;
};

class Follower {
 public:
  /// `q_rest`: the open-position posture (all joints; its arm and trunk entries are the
  /// impedance setpoints). `feet`: ankle poses on the ground at the start.
  Follower(const HumanBody& body, FollowerParams p, std::vector<PatternStep> pattern, unsigned seed,
           const Eigen::VectorXd& q_rest, std::array<FootPose, 2> feet, const Eigen::Vector3d& com,
           const Eigen::Isometry3d& X_W_pelvis);

  /// The robot starts a sentence. Only one the follower perceived (audio on, a word it knows)
  /// counts as the robot speaking before its steps.
  void hear(const SpeechCue& s) {
    if (perception_.hear(s)) heard_speech_ = true;
  }
  /// One control tick of length dt.
  FollowerOutput update(const FollowerInput& in, double dt);
  /// The trial's end at t (s): the Review of the last step committed, if one is pending.
  std::vector<FollowerEvent> finish(double t);

  const FollowerParams& params() const { return p_; }
  const Eigen::VectorXd& restPosture() const { return q_rest_; }
  const std::vector<std::string>& jointNames() const { return names_; }
  double familiarity() const;
  int stepsTaken() const { return steps_; }
  const BalanceController& balance() const { return balance_; }
  /// The balance controller's output of the last update.
  const BalanceController::Output& lastBalance() const { return last_balance_; }

 private:
  void decide(const FollowerInput& in, FollowerOutput& out);
  /// Whether the best foot's posterior has reached calcDecisionBound at t (always when not
  /// deliberating); the slack is the leader's step period seen (else expected_step_period_s)
  /// less the follower's own step duration.
  bool evidenceReachesBound(double t) const;
  /// Before lift-off, the step of the other foot when the evidence now favours that foot:
  /// the weight shift turns to the other side (a correction). After lift-off the foot stays.
  void reconsiderFoot(double t);
  /// Whether percept pc belongs to a step the follower already answered (a follower ahead of
  /// the robot): it is not evidence for the next. `reviewable`: it belongs to the step
  /// committed last, whose belief it then updates.
  bool isAnswered(const Percept& pc, bool& reviewable);
  /// The step just committed (h) becomes the one under review; the one before is reviewed.
  void startReview(double t, int h, FollowerOutput& out);
  /// The Review event of the step under review at t, and none pending after it.
  FollowerEvent review(double t);
  FootPose stepTarget(int h) const;

  FollowerParams p_;
  std::vector<std::string> names_;
  std::vector<PatternStep> pattern_;
  Perception perception_;
  Decision decision_;
  /// The belief in the step committed last (review_step_), with the evidence about that robot
  /// step that arrived after the commit; reviewed when the next step commits or at finish().
  Decision review_;
  Decision decided_;  ///< the belief at the last Decision (the step it started with)
  int review_step_ = -1;  ///< -1: none pending
  double first_percept_t_ = std::numeric_limits<double>::quiet_NaN();  ///< this window's, s
  BalanceController balance_;
  std::array<JointChain, 2> legs_;
  std::array<std::vector<int>, 2> leg_index_;  ///< chain joint -> revolute joint index
  Eigen::VectorXd q_rest_, q_c_;
  double pelvis_height_ = 0, pelvis_yaw_ = 0;
  Eigen::Vector2d pelvis_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_prev_ = Eigen::Vector2d::Zero();
  bool have_com_prev_ = false;
  // Step cycle: percepts stimulated after window_start_ count for the next step.
  double window_start_ = -1e9;
  double go_percept_t_ = 0;  ///< that percept's arrival time (FollowerEvent::go_t)
  double go_tick_t_ = 0;     ///< the tick at which it arrived
  bool go_ = false, stepping_ = false;
  bool heard_speech_ = false;  ///< the robot speaks before its steps in this trial
  PerceptChannel go_channel_ = PerceptChannel::None;
  BalanceController::Output last_balance_;
  int step_foot_ = -1, expected_ = 0, steps_ = 0;
  std::map<PerceptChannel, int> per_step_seen_;  ///< once-per-step percepts seen, by channel
  /// The robot step of each episode (channel, its first crossing's time) seen without the feet.
  std::map<std::pair<PerceptChannel, double>, int> episode_step_;
};

}  // namespace duet::human
