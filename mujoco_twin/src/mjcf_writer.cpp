#include "mjcf_writer.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "duet/constants.h"

namespace duet::mujoco_twin::detail {
namespace {

using SimTK::MobilizedBody;
using SimTK::Transform;
using SimTK::Vec3;

/// Round-trip precision, so the twin's numbers are duet's to the last bit MuJoCo parses.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string vec(const Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
std::string quat(const SimTK::Rotation& R) {
  const SimTK::Vec4 q = R.convertRotationToQuaternion().asVec4();  // w x y z, as MJCF's quat
  return num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]);
}

/// Joint stiffness, damping and spring reference of an impedance joint.
struct Passive {
  double k = 0, d = 0, q_ref = 0;
};

class Writer {
 public:
  Writer(const coupling::CoSimulation& sim, const TwinOptions& o) : sim_(sim), o_(o) {
    const auto& matter = sim.matter();
    children_.resize(std::size_t(matter.getNumBodies()));
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b)
      children_[matter.getMobilizedBody(b).getParentMobilizedBody().getMobilizedBodyIndex()].push_back(b);
    const coupling::GroundContact& ground = sim.ground();
    for (int box = 0; box < ground.numBoxes(); ++box)
      for (const Vec3& c : ground.boxCornersOnBody(box)) corners_[int(ground.boxBody(box))].push_back(c);
    if (const coupling::HumanPartner* partner = sim.partner())
      for (const auto& j : partner->jointImpedances()) passive_[int(j.body)] = Passive{j.k, j.d, j.q_ref};
  }

  std::string write() {
    const double h = o_.step_s;
    out_ << "<mujoco model=\"duet_twin\">\n"
         << "  <compiler inertiafromgeom=\"false\" balanceinertia=\"true\"/>\n"
         // MuJoCo's Euler: semi-implicit, joint damping implicit (twin.h).
         << "  <option timestep=\"" << num(h) << "\" integrator=\"Euler\" gravity=\"0 0 " << num(-kGravity)
         << "\"/>\n"
         // Friction as duet's ground contact (mu 0.8); MuJoCo's stiffest safe contact reference
         // at this step: time constant 2h (the refsafe bound), damping ratio 1.
         << "  <default><geom friction=\"" << num(sim_.ground().params().friction_coefficient)
         << " 0.005 0.0001\" condim=\"3\" solref=\"" << num(2 * h) << " 1\"/></default>\n"
         << "  <worldbody>\n"
         << "    <geom name=\"floor\" type=\"plane\" size=\"50 50 1\" contype=\"0\" conaffinity=\"1\"/>\n";
    for (SimTK::MobilizedBodyIndex c : children_[0]) writeBody(c, 2);
    out_ << "  </worldbody>\n  <actuator>\n";
    for (const Servo& s : findServos(sim_))
      out_ << "    <general name=\"a" << s.body << "\" joint=\"" << jointName(s.body)
           << "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"1\" biasprm=\"0 -1 -1\""
           << " ctrllimited=\"false\" forcelimited=\"false\"/>\n";
    out_ << "  </actuator>\n</mujoco>\n";
    return out_.str();
  }

 private:
  void writeBody(SimTK::MobilizedBodyIndex b, int depth) {
    const MobilizedBody& mobod = sim_.matter().getMobilizedBody(b);
    const std::string pad(std::size_t(2 * depth), ' ');
    const Transform X_PF = mobod.getDefaultInboardFrame(), X_BM = mobod.getDefaultOutboardFrame();
    const bool is_free = MobilizedBody::Free::isInstanceOf(mobod);
    if (is_free && mobod.getParentMobilizedBody().getMobilizedBodyIndex() != 0)
      throw std::runtime_error("mujoco twin: a Free mobilizer below another body is not mapped");
    if (!is_free && !MobilizedBody::Pin::isInstanceOf(mobod) && !MobilizedBody::Weld::isInstanceOf(mobod))
      throw std::runtime_error("mujoco twin: body " + std::to_string(int(b)) + "'s mobilizer is not mapped");
    // The body's frame at q = 0 in its parent's: X_PF X_FM(0) X_MB with X_FM(0) = identity. A
    // freejoint's q is the body's pose in the world, set from duet's state later.
    const Transform X_PB0 = is_free ? Transform() : X_PF * ~X_BM;
    out_ << pad << "<body name=\"" << bodyName(b) << "\" pos=\"" << vec(X_PB0.p()) << "\" quat=\""
         << quat(X_PB0.R()) << "\">\n";
    if (is_free) {
      out_ << pad << "  <freejoint name=\"" << jointName(b) << "\"/>\n";
    } else if (MobilizedBody::Pin::isInstanceOf(mobod)) {
      out_ << pad << "  <joint name=\"" << jointName(b) << "\" type=\"hinge\" limited=\"false\" pos=\""
           << vec(X_BM.p()) << "\" axis=\"" << vec(X_BM.R().z().asVec3()) << "\"";
      if (auto it = passive_.find(int(b)); it != passive_.end())
        out_ << " stiffness=\"" << num(it->second.k) << "\" damping=\"" << num(it->second.d)
             << "\" springref=\"" << num(it->second.q_ref) << "\"";
      out_ << "/>\n";
    }
    const SimTK::MassProperties& mp = mobod.getBody().getDefaultRigidBodyMassProperties();
    const SimTK::Inertia I_C = mp.calcCentralInertia();  // about the COM, body axes
    const Vec3 moments = I_C.getMoments(), products = I_C.getProducts();  // xx yy zz, xy xz yz
    out_ << pad << "  <inertial pos=\"" << vec(mp.getMassCenter()) << "\" mass=\"" << num(mp.getMass())
         << "\" fullinertia=\"" << vec(moments) << " " << vec(products) << "\"/>\n";
    for (const Vec3& c : corners_[int(b)])
      out_ << pad << "  <geom type=\"sphere\" size=\"" << num(o_.sphere_radius_m) << "\" pos=\"" << vec(c)
           << "\" contype=\"1\" conaffinity=\"0\"/>\n";
    for (SimTK::MobilizedBodyIndex c : children_[b]) writeBody(c, depth + 1);
    out_ << pad << "</body>\n";
  }

  const coupling::CoSimulation& sim_;
  const TwinOptions& o_;
  std::ostringstream out_;
  std::vector<std::vector<SimTK::MobilizedBodyIndex>> children_;
  std::map<int, std::vector<Vec3>> corners_;
  std::map<int, Passive> passive_;
};

}  // namespace

std::string bodyName(int b) { return "b" + std::to_string(b); }
std::string jointName(int b) { return "j" + std::to_string(b); }

std::vector<Servo> findServos(const coupling::CoSimulation& sim) {
  std::vector<Servo> servos;
  for (const multibody::JointMobilizer& j : sim.robot().built().joints)
    if (!j.locked) servos.push_back(Servo{int(j.body), multibody::ServoParams{}});
  if (const coupling::HumanPartner* partner = sim.partner())
    for (SimTK::MobilizedBodyIndex b : partner->servoedJointBodies())
      servos.push_back(Servo{int(b), partner->legServo()});
  return servos;
}

std::string writeMjcf(const coupling::CoSimulation& sim, const TwinOptions& o) { return Writer(sim, o).write(); }

}  // namespace duet::mujoco_twin::detail
