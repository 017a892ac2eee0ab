#include "duet/mujoco_twin/twin.h"

#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "duet/experiments/bench.h"
#include "mjcf_writer.h"

namespace duet::mujoco_twin {

using SimTK::Vec3;
using detail::jointName;

/// A held pair of palms: human point p_H on body `human`, its rest point a_R on the robot palm
/// plane (normal n_R), both in their MuJoCo body frames (= duet's body frames).
struct Twin::Spring {
  int human = -1, robot = -1;
  Vec3 p_H, a_R, n_R;
  double kn = 0, kt = 0, cn = 0, ct = 0;
};

/// The impedance's shoulder-elbow coupling term on dof `dof`: k_c (q_ref_c - q_c) - d_c u_c.
struct Twin::Coupled {
  int dof = -1, other_qpos = -1, other_dof = -1;
  double k_c = 0, d_c = 0, q_ref_c = 0;
};

namespace {

/// A servoed joint's armature (rotor inertia) a = 1.25 zeta w h I, with I its load inertia.
/// MuJoCo's Euler step (its default and its fastest) applies the servo's kv = 2 zeta w I
/// explicitly, which is stable while h kv / a < 2, i.e. a > zeta w h I (0.12 I at w = 60 rad/s,
/// h = 2 ms); 1.25 is the margin. MuJoCo's implicit integrator, which takes kv implicitly, still
/// needed an armature (measured on the coupled hold: 1e-4 I hops off the floor within 2 s, 1e-2 I
/// stands) because it solves the contacts with M alone, and ran 5x slower (6.6x against 32.7x
/// real time on CPU time, both standing with the contact forces at the weight). The servo's
/// bandwidth on its load becomes w / sqrt(1.15) at the defaults, 7% below duet's.
constexpr double kArmatureMargin = 1.25;

mjModel* compile(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of fixed arrays in MuJoCo 2.2
  mj_defaultVFS(vfs.get());
  const char* name = "duet_twin.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0)
    throw std::runtime_error("mujoco twin: cannot make the in-memory file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("mujoco twin: ") + error);
  return m;
}

Vec3 vec3(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }
/// A body's rotation matrix (MuJoCo's row-major xmat) times v.
Vec3 rotate(const mjtNum* R, const Vec3& v) {
  return Vec3(R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
              R[6] * v[0] + R[7] * v[1] + R[8] * v[2]);
}
Vec3 rotateBack(const mjtNum* R, const Vec3& v) {
  return Vec3(R[0] * v[0] + R[3] * v[1] + R[6] * v[2], R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
              R[2] * v[0] + R[5] * v[1] + R[8] * v[2]);
}

/// Velocity (Ground) of the point p_G fixed on body b (after the velocity stage).
Vec3 pointVelocity(const mjModel* m, const mjData* d, int b, const Vec3& p_G) {
  mjtNum v[6];  // [angular; linear at the body origin], world axes
  mj_objectVelocity(m, d, mjOBJ_XBODY, b, v, 0);
  return Vec3(v[3], v[4], v[5]) + Vec3(v[0], v[1], v[2]) % (p_G - vec3(d->xpos + 3 * b));
}

/// The subject's (every body under the same free root as joint j) inertia about joint j's
/// world axis, kg m^2 (after mj_forward).
double loadInertia(const mjModel* m, const mjData* d, int j) {
  const Vec3 p = vec3(d->xanchor + 3 * j), a = vec3(d->xaxis + 3 * j);
  const int root = m->body_rootid[m->jnt_bodyid[j]];
  double I = 0;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != root) continue;
    const Vec3 a_B = rotateBack(d->ximat + 9 * b, a);  // the axis in the principal axes
    const Vec3 I_p = vec3(m->body_inertia + 3 * b);
    const Vec3 r = vec3(d->xipos + 3 * b) - p;
    const double along = ~r * a;
    I += I_p[0] * a_B[0] * a_B[0] + I_p[1] * a_B[1] * a_B[1] + I_p[2] * a_B[2] * a_B[2] +
         m->body_mass[b] * (~r * r - along * along);
  }
  return I;
}

}  // namespace

Twin::Twin(const coupling::CoSimulation& sim, TwinOptions o) : o_(o) {
  const SimTK::State& s = sim.getState();
  sim.system().realize(s, SimTK::Stage::Velocity);
  mjcf_ = detail::writeMjcf(sim, o_);
  m_ = compile(mjcf_);
  d_ = mj_makeData(m_);
  const auto& matter = sim.matter();
  // Duet's state: hinge angles and rates, free bodies' poses and velocities.
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const int j = mj_name2id(m_, mjOBJ_JOINT, jointName(b).c_str());
    if (j < 0) continue;  // welded
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(b);
    mjtNum* q = d_->qpos + m_->jnt_qposadr[j];
    mjtNum* u = d_->qvel + m_->jnt_dofadr[j];
    if (m_->jnt_type[j] == mjJNT_HINGE) {
      q[0] = mobod.getOneQ(s, 0);
      u[0] = mobod.getOneU(s, 0);
      continue;
    }
    roots_.push_back(m_->jnt_bodyid[j]);
    const SimTK::Transform& X_GB = mobod.getBodyTransform(s);
    const SimTK::Vec4 quat = X_GB.R().convertRotationToQuaternion().asVec4();
    for (int i = 0; i < 3; ++i) q[i] = X_GB.p()[i];
    for (int i = 0; i < 4; ++i) q[3 + i] = quat[i];
    const SimTK::SpatialVec& V = mobod.getBodyVelocity(s);
    const Vec3 w_B = ~X_GB.R() * V[0];  // a freejoint's angular velocity is in the body frame
    for (int i = 0; i < 3; ++i) u[i] = V[1][i], u[3 + i] = w_B[i];
  }
  mj_forward(m_, d_);
  // Servos: kp = w^2 I, kv = 2 zeta w I on the joint's load I (twin.h); held at the start's q,
  // which duet's placement also commands.
  for (const detail::Servo& sv : detail::findServos(sim)) {
    const int a = mj_name2id(m_, mjOBJ_ACTUATOR, ("a" + std::to_string(sv.body)).c_str());
    const int j = m_->actuator_trnid[2 * a];
    const double I = loadInertia(m_, d_, j), w = sv.gains.bandwidth_rad_s;
    const double kp = w * w * I, kv = 2 * sv.gains.damping_ratio * w * I;
    m_->actuator_gainprm[a * mjNGAIN] = kp;
    m_->actuator_biasprm[a * mjNBIAS + 1] = -kp;
    m_->actuator_biasprm[a * mjNBIAS + 2] = -kv;
    d_->ctrl[a] = d_->qpos[m_->jnt_qposadr[j]];
    m_->dof_armature[m_->jnt_dofadr[j]] = kArmatureMargin * sv.gains.damping_ratio * w * o_.step_s * I;
  }
  bias_.assign(std::size_t(m_->nv), 0.0);
  if (const coupling::HumanPartner* partner = sim.partner()) {
    const auto imp = partner->jointImpedances();
    auto dofOf = [&](SimTK::MobilizedBodyIndex b) { return m_->jnt_dofadr[mj_name2id(m_, mjOBJ_JOINT, jointName(b).c_str())]; };
    for (const auto& e : imp) {
      bias_[std::size_t(dofOf(e.body))] += e.tau_bias;
      if (e.coupled < 0) continue;
      const auto& c = imp[std::size_t(e.coupled)];
      const int jc = mj_name2id(m_, mjOBJ_JOINT, jointName(c.body).c_str());
      coupled_.push_back(Coupled{dofOf(e.body), m_->jnt_qposadr[jc], m_->jnt_dofadr[jc], e.k_c, e.d_c, c.q_ref});
    }
    const coupling::HandContact& hands = partner->hands();
    for (int i = 0; i < hands.numPairs(); ++i) {
      const auto& pair = hands.getPair(i);
      Spring sp;
      sp.human = mj_name2id(m_, mjOBJ_BODY, detail::bodyName(pair.human).c_str());
      sp.robot = mj_name2id(m_, mjOBJ_BODY, detail::bodyName(pair.robot).c_str());
      sp.p_H = pair.p_H;
      // Rest point: the human palm point's foot on the robot palm plane at the start, so the
      // spring starts with duet's penetration and no tangential stretch.
      const SimTK::Transform& X_GR = matter.getMobilizedBody(pair.robot).getBodyTransform(s);
      const SimTK::Transform X_GP = X_GR * pair.X_RP;
      const Vec3 p_G = matter.getMobilizedBody(pair.human).getBodyTransform(s) * pair.p_H;
      const Vec3 n = X_GP.R().y().asVec3();
      sp.a_R = ~X_GR * (p_G + (~(X_GP.p() - p_G) * n) * n);
      sp.n_R = pair.X_RP.R().y().asVec3();
      sp.kn = hands.params().normal_stiffness_N_per_m;
      sp.kt = hands.params().tangential_stiffness_N_per_m;
      sp.cn = pair.normal_damping;
      sp.ct = pair.tangential_damping;
      springs_.push_back(sp);
    }
  }
}

Twin::~Twin() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void Twin::applyForces() {
  for (int i = 0; i < m_->nv; ++i) d_->qfrc_applied[i] = bias_[std::size_t(i)];
  for (const Coupled& c : coupled_)
    d_->qfrc_applied[c.dof] += c.k_c * (c.q_ref_c - d_->qpos[c.other_qpos]) - c.d_c * d_->qvel[c.other_dof];
  for (const Spring& sp : springs_) {
    const mjtNum* R = d_->xmat + 9 * sp.robot;
    const Vec3 p = vec3(d_->xpos + 3 * sp.human) + rotate(d_->xmat + 9 * sp.human, sp.p_H);
    const Vec3 a = vec3(d_->xpos + 3 * sp.robot) + rotate(R, sp.a_R);
    const Vec3 n = rotate(R, sp.n_R);
    const Vec3 dx = a - p, dv = pointVelocity(m_, d_, sp.robot, p) - pointVelocity(m_, d_, sp.human, p);
    const double dx_n = ~dx * n, dv_n = ~dv * n;
    const Vec3 f = (sp.kn * dx_n + sp.cn * dv_n) * n + sp.kt * (dx - dx_n * n) + sp.ct * (dv - dv_n * n);
    mjtNum force[3] = {f[0], f[1], f[2]}, minus[3] = {-f[0], -f[1], -f[2]}, zero[3] = {0, 0, 0};
    mjtNum point[3] = {p[0], p[1], p[2]};
    mj_applyFT(m_, d_, force, zero, point, sp.human, d_->qfrc_applied);
    mj_applyFT(m_, d_, minus, zero, point, sp.robot, d_->qfrc_applied);
  }
}

void Twin::step() {
  mj_step1(m_, d_);  // kinematics and velocities of this step's state
  applyForces();
  mj_step2(m_, d_);
}

double Twin::time() const { return d_->time; }
int Twin::numDofs() const { return m_->nv; }

double Twin::totalMass() const {
  double mass = 0;
  for (int b = 1; b < m_->nbody; ++b) mass += m_->body_mass[b];
  return mass;
}

double Twin::calcVerticalContactForce() const {
  double fz = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    mjtNum f[6];  // in the contact frame: normal, then the two tangents
    mj_contactForce(m_, d_, i, f);
    const mjtNum* F = d_->contact[i].frame;
    const double z = f[0] * F[2] + f[1] * F[5] + f[2] * F[8];
    fz += F[2] >= 0 ? z : -z;  // the floor's push up on the body
  }
  return fz;
}

std::vector<Vec3> Twin::rootPositions() const {
  std::vector<Vec3> p;
  for (int b : roots_) p.push_back(vec3(d_->xpos + 3 * b));
  return p;
}

double Twin::maxRootTilt() const {
  double tilt = 0;
  for (int b : roots_) tilt = std::max(tilt, std::acos(std::clamp(double(d_->xmat[9 * b + 8]), -1.0, 1.0)));
  return tilt;
}

namespace {

template <class Step>
HoldRun timeRun(double duration_s, double step_s, int dofs, Step&& step) {
  HoldRun r;
  r.dofs = dofs;
  r.step_s = step_s;
  const long n = std::lround(duration_s / step_s);
  const double cpu0 = experiments::processCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) step();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_s = experiments::processCpuSeconds() - cpu0;
  r.simulated_s = double(n) * step_s;
  r.real_time_factor = r.simulated_s / r.wall_s;
  r.cpu_real_time_factor = r.simulated_s / r.cpu_s;
  return r;
}

}  // namespace

HoldRun runTwinHold(const coupling::CoSimulation& sim, double duration_s, TwinOptions o) {
  Twin twin(sim, o);
  return timeRun(duration_s, o.step_s, twin.numDofs(), [&] { twin.step(); });
}

std::string humanoidPath() { return DUET_MUJOCO_HUMANOID; }

HoldRun runHumanoid(double duration_s, const std::string& path) {
  char error[1000] = "";
  mjModel* m = path.empty() ? nullptr : mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m)
    throw std::runtime_error("MuJoCo humanoid '" + path + "' (Debian's libmujoco-samples): " +
                             (path.empty() ? "not found at configure time" : error));
  mjData* d = mj_makeData(m);
  const HoldRun r = timeRun(duration_s, m->opt.timestep, m->nv, [&] { mj_step(m, d); });
  mj_deleteData(d);
  mj_deleteModel(m);
  return r;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

}  // namespace duet::mujoco_twin

