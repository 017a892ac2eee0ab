#include "duet/multibody/builder.h"

#include <sstream>

#include "duet/input_error.h"

namespace duet::multibody {
namespace {

using SimTK::MobilizedBody;
using SimTK::Transform;

/// Mass properties of one link, about and in the frame of the body it is merged into.
SimTK::MassProperties linkMassOnBody(const UrdfLink& link, const Transform& X_BL) {
  const double m = link.inertial.mass;
  if (m == 0) return SimTK::MassProperties(0, SimTK::Vec3(0), SimTK::Inertia(0));
  const SimTK::Vec3 p_BC = X_BL * link.inertial.p_LC;
  const SimTK::Mat33 I_C_B = X_BL.R() * link.inertial.I_C_L * ~X_BL.R();
  const SimTK::Inertia I_C(SimTK::SymMat33(I_C_B(0, 0), I_C_B(1, 0), I_C_B(1, 1), I_C_B(2, 0),
                                           I_C_B(2, 1), I_C_B(2, 2)));
  return SimTK::MassProperties(m, p_BC, I_C.shiftFromMassCenter(-p_BC, m));
}

SimTK::MassProperties combine(const SimTK::MassProperties& a, const SimTK::MassProperties& b) {
  const double m = a.getMass() + b.getMass();
  if (m == 0) return a;
  const SimTK::Vec3 com = (a.getMass() * a.getMassCenter() + b.getMass() * b.getMassCenter()) / m;
  return SimTK::MassProperties(m, com, a.getInertia() + b.getInertia());
}

SimTK::DecorativeGeometry decoration(const Shape& s) {
  const SimTK::Vec3 rgb = s.rgba[0] < 0 ? SimTK::Vec3(0.7) : SimTK::Vec3(s.rgba[0], s.rgba[1], s.rgba[2]);
  const double opacity = s.rgba[0] < 0 ? 1.0 : s.rgba[3];
  switch (s.kind) {
    case ShapeKind::Box:
      return SimTK::DecorativeBrick(s.size / 2).setColor(rgb).setOpacity(opacity);
    case ShapeKind::Cylinder:
      // Simbody's cylinder runs along y, URDF's along z.
      return SimTK::DecorativeCylinder(s.size[0], s.size[1] / 2)
          .setTransform(Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::XAxis)))
          .setColor(rgb)
          .setOpacity(opacity);
    case ShapeKind::Sphere:
      return SimTK::DecorativeSphere(s.size[0]).setColor(rgb).setOpacity(opacity);
  }
  return SimTK::DecorativeSphere(0.01);
}

class Builder {
 public:
  Builder(const UrdfModel& model, SimTK::SimbodyMatterSubsystem& matter, const BuildOptions& o)
      : model_(model), matter_(matter), options_(o) {}

  BuiltMultibody build() {
    const std::string& root = model_.rootLink();
    // The root body: collect it and its fixed descendants, then mobilize it.
    std::vector<std::pair<const UrdfLink*, Transform>> group;
    std::vector<const UrdfJoint*> moving;
    collectRigidGroup(root, Transform(), group, moving);
    const SimTK::MassProperties mp = groupMass(group, root);
    SimTK::MobilizedBodyIndex rootIx;
    if (options_.weld_root) {
      rootIx = MobilizedBody::Weld(matter_.updGround(), options_.X_GR, SimTK::Body::Rigid(mp),
                                   Transform())
                   .getMobilizedBodyIndex();
    } else {
      requireMass(mp, root);
      rootIx = MobilizedBody::Free(matter_.updGround(), options_.X_GR, SimTK::Body::Rigid(mp),
                                   Transform())
                   .getMobilizedBodyIndex();
    }
    out_.root = rootIx;
    registerGroup(group, rootIx);
    for (const UrdfJoint* j : moving) addMovingJoint(*j, rootIx);
    // Report joints in file order.
    std::vector<JointMobilizer> ordered;
    for (const auto& j : model_.joints())
      if (auto it = by_name_.find(j.name); it != by_name_.end()) ordered.push_back(it->second);
    out_.joints = ordered;
    for (std::size_t i = 0; i < ordered.size(); ++i) out_.joint_index[ordered[i].name] = int(i);
    return out_;
  }

 private:
  bool excluded(const std::string& link) const { return options_.excluded_links.count(link) != 0; }

  /// Walks fixed joints from `link`, collecting the rigidly attached links (with their pose in
  /// the group's body frame) and the moving joints leaving the group.
  void collectRigidGroup(const std::string& link, const Transform& X_BL,
                         std::vector<std::pair<const UrdfLink*, Transform>>& group,
                         std::vector<const UrdfJoint*>& moving) {
    group.emplace_back(&model_.link(link), X_BL);
    for (const UrdfJoint* j : model_.childJoints(link)) {
      if (excluded(j->child)) continue;
      if (j->kind == JointKind::Fixed) {
        collectRigidGroup(j->child, X_BL * j->X_PJ, group, moving);
      } else if (options_.locked_joints.count(j->name)) {
        // Welded at its zero position: the child joins this body, the joint keeps its limits.
        by_name_[j->name] = JointMobilizer{j->name, j->kind, SimTK::MobilizedBodyIndex(),
                                           j->lower, j->upper, j->velocity, j->effort, true};
        collectRigidGroup(j->child, X_BL * j->X_PJ, group, moving);
      } else {
        moving.push_back(j);
      }
    }
  }

  /// @throws InputError when Simbody cannot use the body's mass properties: each link passes the
  /// reader's checks, but a mass far beyond its inertia (1e105 kg, found by fuzzing) loses the
  /// inertia to rounding in the shift to the body origin and back, and Simbody's own check
  /// (the one topology realization runs) then throws.
  SimTK::MassProperties groupMass(const std::vector<std::pair<const UrdfLink*, Transform>>& group,
                                  const std::string& body) {
    SimTK::MassProperties mp(0, SimTK::Vec3(0), SimTK::Inertia(0));
    for (const auto& [link, X_BL] : group) mp = combine(mp, linkMassOnBody(*link, X_BL));
    try {
      if (mp.getMass() > 0) (void)mp.calcCentralInertia();
    } catch (const SimTK::Exception::Base&) {
      std::ostringstream os;
      os << model_.sourceName() << ": link '" << body << "' <inertial>: mass " << mp.getMass()
         << " kg and its inertia give no physical inertia about the mass centre in double precision";
      throw InputError(os.str());
    }
    out_.mass += mp.getMass();
    return mp;
  }

  void requireMass(const SimTK::MassProperties& mp, const std::string& link) const {
    if (mp.getMass() <= 0)
      throw InputError(model_.sourceName() + ": link '" + link +
                       "' is a moving body with no mass (add an <inertial>)");
  }

  void registerGroup(const std::vector<std::pair<const UrdfLink*, Transform>>& group,
                     SimTK::MobilizedBodyIndex body) {
    SimTK::MobilizedBody& mobod = matter_.updMobilizedBody(body);
    for (const auto& [link, X_BL] : group) {
      out_.links[link->name] = LinkFrame{body, X_BL};
      if (options_.add_visuals)
        for (const Shape& v : link->visuals)
          mobod.addBodyDecoration(X_BL * v.X_LS, decoration(v));
      for (const Shape& c : link->collisions)
        out_.collisions.push_back(BodyShape{link->name, c, body, X_BL * c.X_LS});
    }
  }

  void addMovingJoint(const UrdfJoint& j, SimTK::MobilizedBodyIndex parentBody) {
    const LinkFrame& parent = out_.links.at(j.parent);
    std::vector<std::pair<const UrdfLink*, Transform>> group;
    std::vector<const UrdfJoint*> moving;
    collectRigidGroup(j.child, Transform(), group, moving);
    const SimTK::MassProperties mp = groupMass(group, j.child);
    requireMass(mp, j.child);
    // Rotate the mobilizer frames so the mobilizer's own axis (Pin z, Slider x) is the URDF
    // axis; the same rotation on both sides keeps q = 0 at the URDF zero pose.
    const SimTK::Rotation R_JA = j.kind == JointKind::Prismatic
                                     ? SimTK::Rotation(j.axis_J, SimTK::XAxis)
                                     : SimTK::Rotation(j.axis_J, SimTK::ZAxis);
    const Transform X_PF = parent.X_BL * j.X_PJ * Transform(R_JA);
    const Transform X_BM(R_JA);
    SimTK::MobilizedBody& parentMobod = matter_.updMobilizedBody(parentBody);
    SimTK::MobilizedBodyIndex ix;
    if (j.kind == JointKind::Prismatic)
      ix = MobilizedBody::Slider(parentMobod, X_PF, SimTK::Body::Rigid(mp), X_BM)
               .getMobilizedBodyIndex();
    else
      ix = MobilizedBody::Pin(parentMobod, X_PF, SimTK::Body::Rigid(mp), X_BM)
               .getMobilizedBodyIndex();
    by_name_[j.name] = JointMobilizer{j.name, j.kind, ix, j.lower, j.upper, j.velocity, j.effort};
    registerGroup(group, ix);
    for (const UrdfJoint* c : moving) addMovingJoint(*c, ix);
  }

  const UrdfModel& model_;
  SimTK::SimbodyMatterSubsystem& matter_;
  const BuildOptions& options_;
  BuiltMultibody out_;
  std::map<std::string, JointMobilizer> by_name_;
};

}  // namespace

const JointMobilizer& BuiltMultibody::joint(const std::string& name) const {
  auto it = joint_index.find(name);
  if (it == joint_index.end()) throw InputError("unknown joint '" + name + "'");
  return joints[it->second];
}

const LinkFrame& BuiltMultibody::link(const std::string& name) const {
  auto it = links.find(name);
  if (it == links.end()) throw InputError("unknown link '" + name + "'");
  return it->second;
}

BuiltMultibody buildMultibody(const UrdfModel& model, SimTK::SimbodyMatterSubsystem& matter,
                              const BuildOptions& options) {
  for (const auto& l : options.excluded_links)
    if (!model.hasLink(l))
      throw InputError(model.sourceName() + ": cannot exclude unknown link '" + l + "'");
  for (const auto& name : options.locked_joints) {
    bool moving = false;
    for (const auto& j : model.joints()) moving |= j.name == name && j.kind != JointKind::Fixed;
    if (!moving)
      throw InputError(model.sourceName() + ": cannot lock '" + name + "': no such moving joint");
  }
  return Builder(model, matter, options).build();
}

}  // namespace duet::multibody
