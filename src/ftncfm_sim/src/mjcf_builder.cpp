#include "ftncfm_sim/mjcf_builder.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace ftncfm {
namespace sim {

namespace {

std::string vec(std::initializer_list<double> v) {
  std::ostringstream os;
  os.precision(9);
  bool first = true;
  for (double x : v) {
    if (!first) os << ' ';
    os << x;
    first = false;
  }
  return os.str();
}

template <size_t N>
std::string vec(const std::array<double, N>& a) {
  std::ostringstream os;
  os.precision(9);
  for (size_t i = 0; i < N; ++i) os << (i ? " " : "") << a[i];
  return os.str();
}

// Object masses: graspables are light so the gripper holds them; receptacles heavier so pushes
// and drops barely move them.
double objectMass(const ObjectSpec& o) {
  if (o.shape == "bowl") return 0.4;
  if (o.shape == "plate" || o.shape == "pad") return 0.3;
  return 0.08;
}

void writeObject(std::ostringstream& x, const ObjectSpec& o) {
  const std::string rgba = vec(o.rgba);
  x << "    <body name=\"" << o.name << "\" pos=\"" << vec(o.pos) << "\" quat=\"" << vec(o.quat)
    << "\">\n";
  x << "      <freejoint name=\"" << o.name << "_joint\"/>\n";
  // Explicit inertia keeps the mass independent of scaling edits' effect on contact stability.
  x << "      <inertial pos=\"0 0 " << (o.shape == "bowl" ? o.size[1] * 0.3 : 0.0) << "\" mass=\""
    << objectMass(o) << "\" diaginertia=\"" << vec({1e-4, 1e-4, 1e-4}) << "\"/>\n";
  const std::string g = "      <geom name=\"" + o.name;
  if (o.shape == "cube") {
    x << g << "\" type=\"box\" size=\"" << vec({o.size[0], o.size[0], o.size[0]}) << "\" rgba=\""
      << rgba << "\"/>\n";
  } else if (o.shape == "cylinder") {
    x << g << "\" type=\"cylinder\" size=\"" << vec({o.size[0], o.size[1]}) << "\" rgba=\"" << rgba
      << "\"/>\n";
  } else if (o.shape == "sphere") {
    // Rolling friction (condim 6) so a released ball comes to rest.
    x << g << "\" type=\"sphere\" size=\"" << o.size[0] << "\" rgba=\"" << rgba
      << "\" condim=\"6\" friction=\"1 0.01 0.002\"/>\n";
  } else if (o.shape == "plate") {
    x << g << "\" type=\"cylinder\" size=\"" << vec({o.size[0], o.size[1]}) << "\" rgba=\"" << rgba
      << "\"/>\n";
  } else if (o.shape == "pad") {
    x << g << "\" type=\"box\" size=\"" << vec({o.size[0], o.size[0], o.size[1]}) << "\" rgba=\""
      << rgba << "\"/>\n";
  } else if (o.shape == "bowl") {
    const double in = o.size[0], h = o.size[1], t = 0.006, floor = 0.004;
    x << g << "\" type=\"box\" pos=\"0 0 " << floor << "\" size=\""
      << vec({in + 2 * t, in + 2 * t, floor}) << "\" rgba=\"" << rgba << "\"/>\n";
    const double wz = h / 2;
    x << g << "_wall_l\" type=\"box\" pos=\"" << vec({-(in + t), 0, wz}) << "\" size=\""
      << vec({t, in + 2 * t, wz}) << "\" rgba=\"" << rgba << "\"/>\n";
    x << g << "_wall_r\" type=\"box\" pos=\"" << vec({in + t, 0, wz}) << "\" size=\""
      << vec({t, in + 2 * t, wz}) << "\" rgba=\"" << rgba << "\"/>\n";
    x << g << "_wall_f\" type=\"box\" pos=\"" << vec({0, -(in + t), wz}) << "\" size=\""
      << vec({in, t, wz}) << "\" rgba=\"" << rgba << "\"/>\n";
    x << g << "_wall_b\" type=\"box\" pos=\"" << vec({0, in + t, wz}) << "\" size=\""
      << vec({in, t, wz}) << "\" rgba=\"" << rgba << "\"/>\n";
  } else {
    throw std::invalid_argument("mjcf: unknown shape '" + o.shape + "' of object '" + o.name + "'");
  }
  x << "    </body>\n";
}

}  // namespace

std::string buildMjcf(const SceneSpec& spec, int offwidth, int offheight) {
  spec.validate();
  using W = Workspace;
  std::ostringstream x;
  x.precision(9);
  x << "<mujoco model=\"ftncfm_tabletop_" << spec.task << "\">\n";
  x << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  // Elliptic cones with a high impratio keep grasped objects from slipping.
  x << "  <option timestep=\"0.002\" gravity=\"0 0 -9.81\" cone=\"elliptic\" impratio=\"10\"/>\n";
  // Speed: no shadows, no reflections, plain headlight; the offscreen buffer fits the render size.
  x << "  <visual>\n"
    << "    <global offwidth=\"" << std::max(offwidth, 16) << "\" offheight=\""
    << std::max(offheight, 16) << "\"/>\n"
    << "    <quality shadowsize=\"0\" offsamples=\"4\"/>\n"
    << "    <headlight ambient=\"0.45 0.45 0.45\" diffuse=\"0.45 0.45 0.45\" specular=\"0 0 0\"/>\n"
    << "    <map znear=\"0.02\" zfar=\"5\"/>\n"
    << "  </visual>\n";
  x << "  <default>\n"
    << "    <geom friction=\"1 0.005 0.0001\" solref=\"0.01 1\"/>\n"
    << "  </default>\n";
  x << "  <worldbody>\n";
  x << "    <light name=\"sun\" directional=\"true\" pos=\"0 -0.3 1.5\" dir=\"0 0.3 -1\" "
       "castshadow=\"false\" diffuse=\"0.45 0.45 0.45\" specular=\"0 0 0\"/>\n";
  x << "    <geom name=\"table\" type=\"box\" pos=\"0 0 -0.025\" size=\""
    << vec({W::kTableHalfX, W::kTableHalfY, 0.025}) << "\" rgba=\"0.42 0.42 0.45 1\"/>\n";
  // Camera in front of the table (-y), above it, looking at the workspace centre.
  x << "    <camera name=\"" << kCameraName << "\" pos=\"0 -0.50 0.70\" "
    << "xyaxes=\"1 0 0 0 0.8137 0.5812\" fovy=\"" << W::kCameraFovy << "\"/>\n";
  // Gantry: slide x, slide y, slide z; the gripper body origin is the fingertip centre.
  x << "    <body name=\"gantry_x\">\n"
    << "      <joint name=\"ee_x\" type=\"slide\" axis=\"1 0 0\" range=\""
    << vec({-W::kGripperHalfX - 0.02, W::kGripperHalfX + 0.02}) << "\" damping=\"120\"/>\n"
    << "      <inertial pos=\"0 0 0.3\" mass=\"1.0\" diaginertia=\"0.01 0.01 0.01\"/>\n"
    << "      <body name=\"gantry_y\">\n"
    << "        <joint name=\"ee_y\" type=\"slide\" axis=\"0 1 0\" range=\""
    << vec({-W::kGripperHalfY - 0.02, W::kGripperHalfY + 0.02}) << "\" damping=\"90\"/>\n"
    << "        <inertial pos=\"0 0 0.3\" mass=\"0.5\" diaginertia=\"0.01 0.01 0.01\"/>\n"
    << "        <body name=\"gripper\">\n"
    << "          <joint name=\"ee_z\" type=\"slide\" axis=\"0 0 1\" range=\""
    << vec({0.0, W::kGripperMaxZ + 0.02}) << "\" damping=\"60\"/>\n"
    << "          <inertial pos=\"0 0 0.08\" mass=\"0.3\" diaginertia=\"0.001 0.001 0.001\"/>\n"
    << "          <site name=\"" << kEndEffectorSite
    << "\" pos=\"0 0 0\" size=\"0.005\" rgba=\"0 0 0 0\"/>\n"
    << "          <geom name=\"palm\" type=\"box\" pos=\"0 0 0.082\" size=\"0.068 0.022 0.012\" "
       "rgba=\"0.15 0.15 0.15 1\"/>\n"
    << "          <geom name=\"mast\" type=\"box\" pos=\"0 0 0.16\" size=\"0.01 0.01 0.065\" "
       "rgba=\"0.15 0.15 0.15 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  for (int side : {-1, 1}) {
    const std::string n = side < 0 ? "finger_left" : "finger_right";
    x << "          <body name=\"" << n << "\" pos=\"" << vec({side * 0.055, 0, 0.035}) << "\">\n"
      << "            <joint name=\"" << n << "\" type=\"slide\" axis=\""
      << vec({-side * 1.0, 0, 0}) << "\" range=\"" << vec({0.0, W::kFingerTravel})
      << "\" damping=\"4\"/>\n"
      << "            <inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n"
      << "            <geom name=\"" << n
      << "\" type=\"box\" size=\"0.008 0.02 0.035\" rgba=\"0.25 0.25 0.25 1\" "
         "friction=\"1.5 0.01 0.001\" condim=\"4\"/>\n"
      << "          </body>\n";
  }
  x << "        </body>\n      </body>\n    </body>\n";
  for (const auto& o : spec.objects) writeObject(x, o);
  x << "  </worldbody>\n";
  x << "  <actuator>\n"
    << "    <position name=\"act_x\" joint=\"ee_x\" kp=\"2000\" ctrlrange=\""
    << vec({-W::kGripperHalfX, W::kGripperHalfX}) << "\"/>\n"
    << "    <position name=\"act_y\" joint=\"ee_y\" kp=\"2000\" ctrlrange=\""
    << vec({-W::kGripperHalfY, W::kGripperHalfY}) << "\"/>\n"
    << "    <position name=\"act_z\" joint=\"ee_z\" kp=\"2000\" ctrlrange=\""
    << vec({W::kGripperMinZ, W::kGripperMaxZ}) << "\"/>\n"
    << "    <position name=\"act_finger_left\" joint=\"finger_left\" kp=\"300\" ctrlrange=\"0 "
    << W::kFingerTravel << "\" forcerange=\"-15 15\"/>\n"
    << "    <position name=\"act_finger_right\" joint=\"finger_right\" kp=\"300\" ctrlrange=\"0 "
    << W::kFingerTravel << "\" forcerange=\"-15 15\"/>\n"
    << "  </actuator>\n";
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace sim
}  // namespace ftncfm
