// URDF reader via urdfdom. Links become bodies; the root link is welded to ground.
// revolute/continuous -> one rotation about the joint axis, prismatic -> one translation,
// fixed -> weld, floating -> 6 coordinates. The joint frame is the child link frame
// (URDF convention), so X_BM = identity and X_PF = the joint origin.
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "multibody/model.h"

namespace cosim::multibody {
namespace {

Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

// The joints must form a tree over the links (each link the child of at most one
// joint, never its own parent, no loop): urdfdom builds links that own their
// children before it checks, and a loop leaks them. Checked first, naming the
// joint and its line.
void CheckJointTree(const std::string& text, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ModelError(path + ":" + std::to_string(doc.ErrorLineNum()) + ": malformed XML: " + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(path + ": no <robot> element");
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* jn = j->Attribute("name");
    const std::string where = path + ":" + std::to_string(j->GetLineNum()) + ": joint '" + (jn ? jn : "?") + "'";
    const tinyxml2::XMLElement* pe = j->FirstChildElement("parent");
    const tinyxml2::XMLElement* ce = j->FirstChildElement("child");
    const char* p = pe ? pe->Attribute("link") : nullptr;
    const char* c = ce ? ce->Attribute("link") : nullptr;
    if (!p || !c) continue;  // urdfdom reports a missing parent or child itself
    if (std::string(p) == c) throw ModelError(where + ": link '" + c + "' is its own parent");
    if (!parent_of.emplace(c, p).second)
      throw ModelError(where + ": link '" + c + "' is already the child of another joint (a URDF is a tree)");
  }
  for (const auto& [child, unused] : parent_of) {
    std::set<std::string> seen = {child};
    for (auto it = parent_of.find(child); it != parent_of.end(); it = parent_of.find(it->second))
      if (!seen.insert(it->second).second)
        throw ModelError(path + ": the joints form a loop through link '" + it->second + "' (a URDF is a tree)");
  }
}

}  // namespace

Model ReadUrdf(const std::string& path, bool print_warning) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::ostringstream ss;
  ss << in.rdbuf();
  CheckJointTree(ss.str(), path);
  urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(ss.str());
  if (!u) throw ModelError(path + ": urdfdom could not parse the URDF (see its message above)");
  Model m;
  m.name = u->getName();
  m.source_path = path;
  urdf::LinkConstSharedPtr root = u->getRoot();
  if (!root) throw ModelError(path + ": URDF has no root link");
  // Bodies, parents before children (breadth-first from the root).
  std::vector<urdf::LinkConstSharedPtr> order = {root};
  for (size_t i = 0; i < order.size(); ++i)
    for (const auto& ch : order[i]->child_links) order.push_back(ch);
  for (const auto& l : order) {
    Body b;
    b.name = l->name;
    if (b.name == "ground") throw ModelError(path + ": link named 'ground' is reserved");
    if (l->inertial) {
      const Eigen::Isometry3d X = ToIso(l->inertial->origin);
      b.mass = l->inertial->mass;
      b.mass_center = X.translation();
      Eigen::Matrix3d I;
      I << l->inertial->ixx, l->inertial->ixy, l->inertial->ixz, l->inertial->ixy, l->inertial->iyy,
          l->inertial->iyz, l->inertial->ixz, l->inertial->iyz, l->inertial->izz;
      const Eigen::Matrix3d Ib = X.linear() * I * X.linear().transpose();
      b.inertia = {Ib(0, 0), Ib(1, 1), Ib(2, 2), Ib(0, 1), Ib(0, 2), Ib(1, 2)};
      if (!(b.mass >= 0)) throw ModelError(path + ": link '" + b.name + "': negative mass");
    }
    for (const auto& v : l->visual_array)
      if (v && v->geometry && v->geometry->type == urdf::Geometry::MESH)
        b.mesh_files.push_back(std::static_pointer_cast<urdf::Mesh>(v->geometry)->filename);
    if (!l->collision_array.empty())
      m.ignored.push_back("collision geometry of link '" + l->name + "'");
    m.bodies.push_back(b);
    Joint j;
    if (l == root) {
      j.name = "ground_" + l->name;
      j.type = JointType::kWeld;
      j.parent_body = "ground";
      j.child_body = l->name;
      m.joints.push_back(j);
      continue;
    }
    const urdf::JointConstSharedPtr uj = l->parent_joint;
    j.name = uj->name;
    j.parent_body = uj->parent_link_name;
    j.child_body = uj->child_link_name;
    j.X_PF = ToIso(uj->parent_to_joint_origin_transform);
    Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    for (int k = 0; k < 6; ++k) {
      j.spatial[k].axis = k % 3 == 0 ? Eigen::Vector3d::UnitX()
                                     : (k % 3 == 1 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
      j.spatial[k].function = ScalarFunction::Constant(0);
    }
    Coordinate co;
    co.name = uj->name;
    if (uj->limits && (uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::PRISMATIC)) {
      co.range_min = uj->limits->lower;
      co.range_max = uj->limits->upper;
      co.clamped = true;
    }
    if (uj->mimic) m.ignored.push_back("mimic of joint '" + uj->name + "' (treated as independent)");
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (axis.norm() < 1e-12) throw ModelError(path + ": joint '" + uj->name + "': zero axis");
        axis.normalize();
        const bool rot = uj->type != urdf::Joint::PRISMATIC;
        const int k = rot ? 0 : 3;
        co.rotational = rot;
        j.spatial[k].axis = axis;
        j.spatial[k].coordinate = co.name;
        j.spatial[k].function = ScalarFunction::Linear(1, 0);
        if (rot) {  // keep the other two rotation axes independent of `axis`
          Eigen::Vector3d a1 = axis.unitOrthogonal();
          j.spatial[1].axis = a1;
          j.spatial[2].axis = axis.cross(a1);
        }
        j.coordinates.push_back(co);
        j.type = JointType::kCustom;
        break;
      }
      case urdf::Joint::FIXED:
        j.type = JointType::kWeld;
        break;
      case urdf::Joint::FLOATING: {
        j.type = JointType::kCustom;
        const char* suffix[6] = {"_rx", "_ry", "_rz", "_tx", "_ty", "_tz"};
        for (int k = 0; k < 6; ++k) {
          Coordinate c6;
          c6.name = uj->name + suffix[k];
          c6.rotational = k < 3;
          j.spatial[k].coordinate = c6.name;
          j.spatial[k].function = ScalarFunction::Linear(1, 0);
          j.coordinates.push_back(c6);
        }
        break;
      }
      default:
        throw ModelError(path + ": joint '" + uj->name + "': unsupported URDF joint type " +
                         std::to_string(static_cast<int>(uj->type)) + " (planar)");
    }
    m.joints.push_back(j);
  }
  if (print_warning && !m.ignored.empty()) std::fprintf(stderr, "%s", m.IgnoredWarning().c_str());
  return m;
}

}  // namespace cosim::multibody
