// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/visualizer_node.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <cstdio>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;
using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

namespace {

std::string baseName(const std::string& ns) {
  std::string s = ns;
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  return s.empty() ? "fel" : s;
}

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

void color(Marker& m, double r, double g, double b, double a = 1.0) {
  m.color.r = static_cast<float>(r);
  m.color.g = static_cast<float>(g);
  m.color.b = static_cast<float>(b);
  m.color.a = static_cast<float>(a);
}

geometry_msgs::Point point(double x, double y, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

}  // namespace

VisualizerNode::VisualizerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  enterWorkingDirectory(nh_);
  const YAML::Node root = readExperiment(nh_, pnh_, "visualizer", {"simulation", "plant", "reference", "visualizer"});
  const config::ConfigNode r(root, "");
  sim_ = config::makeSimulationParams(r["simulation"]);
  const config::ConfigNode pn = r["plant"];
  const auto plant = config::makePlant(pn);
  plant_type_ = plant->type();
  kind_ = viz::sceneKind(plant_type_);
  outputs_ = plant->numOutputs();
  if (plant_type_ == "model_car") car_v_ = plant->parameter("v");
  if (plant_type_ == "two_link") link_l_ = plant->parameter("l");
  if (plant_type_ == "two_inertia") load_side_ = pn.get("output", "motor") == std::string("load");
  reference_ = config::makeReference(r["reference"]);

  const config::ConfigNode v = r.has("visualizer") ? r["visualizer"] : config::ConfigNode(YAML::Node(YAML::NodeType::Map), "visualizer");
  v.allowKeys({"rate", "origin", "frame_prefix", "rms_window", "trail_window", "lane_ahead", "lane_behind",
               "mark_period", "marker_rate"});
  const double rate = v.get("rate", 50.0);
  every_ = v.wrap([&] { return viz::drawEvery(rate, sim_.Ts); });
  if (v.has("origin")) {
    origin_ = v["origin"].asDoubleVector();
    if (origin_.size() != 3) v["origin"].fail("expected [x, y, z] [m]");
  }
  prefix_ = v.get("frame_prefix", baseName(nh_.getNamespace()).c_str());
  if (prefix_.empty() || prefix_.front() == '/' || prefix_.back() == '/')
    v["frame_prefix"].fail("must be a non-empty name without leading or trailing '/'");
  const config::ConfigNode rn = r["reference"];
  const double f = rn.isMap() && (rn.has("period") || rn.has("frequency")) ? config::parseFrequency(rn) : 0.0;
  rms_window_ = v.get("rms_window", f > 0.0 ? 1.0 / f : 1.0);
  trail_window_ = v.get("trail_window", trail_window_);
  lane_ahead_ = v.get("lane_ahead", lane_ahead_);
  lane_behind_ = v.get("lane_behind", lane_behind_);
  mark_period_ = v.get("mark_period", mark_period_);
  const double marker_rate = v.get("marker_rate", 5.0);
  for (const char* k : {"rms_window", "trail_window", "mark_period", "marker_rate"})
    if (!(v.get(k, 1.0) > 0.0)) v[k].fail("must be > 0");
  if (lane_ahead_ < 0.0 || lane_behind_ < 0.0) v[lane_ahead_ < 0.0 ? "lane_ahead" : "lane_behind"].fail("must be >= 0 [s]");
  marker_period_ = 1.0 / marker_rate;

  geometry_msgs::TransformStamped o;
  o.header.frame_id = "world";
  o.child_frame_id = frame("world");
  o.transform.translation.x = origin_[0];
  o.transform.translation.y = origin_[1];
  o.transform.translation.z = origin_[2];
  o.transform.rotation.w = 1.0;
  tf_static_.sendTransform(o);

  if (kind_ == viz::SceneKind::kUrdf) joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  markers_pub_ = pnh_.advertise<MarkerArray>("markers", 1, true);
  // Bounded queues: when this node cannot keep up it drops, the loop never waits for it.
  const auto hints = ros::TransportHints().tcpNoDelay();
  subs_.push_back(nh_.subscribe("plant/output", 2000, &VisualizerNode::onPlant, this, hints));
  subs_.push_back(nh_.subscribe("compensator/feedforward", 2000, &VisualizerNode::onFeedforward, this, hints));
  subs_.push_back(nh_.subscribe("feedback_controller/command", 2000, &VisualizerNode::onFeedback, this, hints));
  subs_.push_back(nh_.subscribe("compensator/status", 10, &VisualizerNode::onStatus, this));
  timer_ = nh_.createWallTimer(ros::WallDuration(marker_period_), &VisualizerNode::onTimer, this);
  publishMarkers();
  ROS_INFO("%s: drawing the %s plant as %s/... every %llu steps", pnh_.getNamespace().c_str(), plant_type_.c_str(),
           prefix_.c_str(), every_);
}

void VisualizerNode::sendFrame(const std::string& child, const viz::Pose& p, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = frame("world");
  t.child_frame_id = frame(child);
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.translation.z = p.z;
  t.transform.rotation = yawQuaternion(p.yaw);
  tf_.sendTransform(t);
}

void VisualizerNode::addTrail(double t, double x, double y) {
  trail_.push_back({t, x, y});
  while (!trail_.empty() && trail_.front().t < t - trail_window_) trail_.pop_front();
  const long long mark = std::llround(std::floor(t / mark_period_ + 1e-9));
  if (mark != last_mark_) {
    last_mark_ = mark;
    marks_.push_back({t, x, y});
  }
  while (!marks_.empty() && marks_.front().t < t - trail_window_) marks_.pop_front();
}

void VisualizerNode::onPlant(const msg::PlantOutput::ConstPtr& m) {
  if (m->step % every_ != 0) return;
  const ros::Time stamp = stampOf(m->step, sim_.Ts);
  t_ = static_cast<double>(m->step) * sim_.Ts;
  step_ = m->step;
  x_ = toVec(m->x);
  y_ = toVec(m->y);
  r_ = reference_.sample(t_).r;
  have_state_ = true;
  dirty_ = true;
  try {
    switch (kind_) {
      case viz::SceneKind::kCar: {
        const viz::Pose p = viz::carPose(x_);
        sendFrame("car", p, stamp);
        addTrail(t_, p.x, p.y);
        break;
      }
      case viz::SceneKind::kUrdf: {
        sensor_msgs::JointState js;
        js.header.stamp = stamp;
        for (const auto& j : viz::jointPositions(plant_type_, x_)) {
          js.name.push_back(j.name);
          js.position.push_back(j.position);
        }
        joints_pub_.publish(js);
        if (plant_type_ == "two_link") {
          viz::Point2 elbow, tip;
          viz::twoLinkKinematics(x_(0), x_(1), link_l_, elbow, tip);
          addTrail(t_, tip.x, tip.y);
        }
        break;
      }
      case viz::SceneKind::kChannels:
        for (int i = 0; i < y_.size(); ++i) sendFrame("output_" + std::to_string(i), viz::channelPose(i, y_(i)), stamp);
        break;
    }
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s", pnh_.getNamespace().c_str(), e.what());
  }
}

void VisualizerNode::onFeedforward(const msg::FeedforwardCommand::ConstPtr& m) {
  law_ = m->law;
  ff_w_ = m->w;  // for the tracking error w - y of the same step (feedback comes after it)
  ff_step_ = m->step;
  if (m->step % every_ != 0) return;
  w_ = toVec(m->w);
  if (kind_ == viz::SceneKind::kCar && w_.size() == 1) {
    const double t = static_cast<double>(m->step) * sim_.Ts;
    wpath_.push_back({t, car_v_ * t, w_(0)});
    while (!wpath_.empty() && wpath_.front().t < t - trail_window_) wpath_.pop_front();
  }
  if (kind_ == viz::SceneKind::kChannels)
    for (int i = 0; i < w_.size(); ++i)
      sendFrame("reference_" + std::to_string(i), viz::channelPose(i, w_(i)), stampOf(m->step, sim_.Ts));
}

void VisualizerNode::onFeedback(const msg::FeedbackCommand::ConstPtr& m) {
  // RMS of the tracking error w - y over the last complete window of rms_window seconds (the
  // error FEL drives to zero; for VFEL the controller's e is u~ - y, not this).
  if (ff_step_ != m->step || ff_w_.size() != m->y.size()) return;
  const long long block = std::llround(std::floor(static_cast<double>(m->step) * sim_.Ts / rms_window_ + 1e-9));
  if (block != rms_block_) {
    if (e_count_) rms_e_ = std::sqrt(e2_sum_ / static_cast<double>(e_count_));
    e2_sum_ = 0.0;
    e_count_ = 0;
    rms_block_ = block;
  }
  for (size_t i = 0; i < m->y.size(); ++i) e2_sum_ += (ff_w_[i] - m->y[i]) * (ff_w_[i] - m->y[i]);
  ++e_count_;
}

void VisualizerNode::onStatus(const msg::LearningStatus::ConstPtr& m) {
  law_ = m->law;
  gain_type_ = m->gain_type;
}

void VisualizerNode::onTimer(const ros::WallTimerEvent&) {
  // New state: at marker_rate; otherwise once a second (a late rviz, a screenshot's wait).
  if (dirty_ || (ros::WallTime::now() - last_markers_).toSec() >= 1.0) publishMarkers();
}

Marker VisualizerNode::marker(const std::string& ns, int id, int type, const std::string& frame_id) const {
  Marker m;
  m.header.frame_id = frame_id;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.frame_locked = true;
  return m;
}

void VisualizerNode::addBody(MarkerArray& a) const {
  if (kind_ == viz::SceneKind::kCar) {
    // Body and four wheels of a car of length l (drawn at 1.6 l, so that it shows at lane scale).
    Marker b = marker("car", 0, Marker::CUBE, frame("car"));
    b.scale.x = 0.4;
    b.scale.y = 0.2;
    b.scale.z = 0.1;
    b.pose.position.z = 0.08;
    color(b, 0.85, 0.15, 0.15);
    a.markers.push_back(b);
    int id = 1;
    for (double dx : {-0.13, 0.13})
      for (double dy : {-0.11, 0.11}) {
        Marker w = marker("car", id++, Marker::CYLINDER, frame("car"));
        w.scale.x = w.scale.y = 0.08;
        w.scale.z = 0.03;
        w.pose.position.x = dx;
        w.pose.position.y = dy;
        w.pose.position.z = 0.04;
        w.pose.orientation.x = std::sqrt(0.5);  // axle along y
        w.pose.orientation.w = std::sqrt(0.5);
        color(w, 0.1, 0.1, 0.1);
        a.markers.push_back(w);
      }
  } else if (kind_ == viz::SceneKind::kChannels) {
    for (int i = 0; i < outputs_; ++i) {
      Marker c = marker("output", i, Marker::CUBE, frame("output_" + std::to_string(i)));
      c.scale.x = c.scale.y = c.scale.z = 0.15;
      color(c, 0.85, 0.15, 0.15);
      a.markers.push_back(c);
      Marker g = marker("reference", i, Marker::CUBE, frame("reference_" + std::to_string(i)));
      g.scale.x = g.scale.y = g.scale.z = 0.17;
      color(g, 0.1, 0.7, 0.2, 0.35);
      a.markers.push_back(g);
    }
    Marker rail = marker("rails", 0, Marker::LINE_LIST, frame("world"));
    rail.scale.x = 0.01;
    color(rail, 0.5, 0.5, 0.55);
    for (int i = 0; i < outputs_; ++i) {
      const viz::Pose p = viz::channelPose(i, 0.0);
      rail.points.push_back(point(-2.0, p.y, -0.1));
      rail.points.push_back(point(2.0, p.y, -0.1));
    }
    a.markers.push_back(rail);
  }
}

void VisualizerNode::addReferencePath(MarkerArray& a) const {
  if (kind_ == viz::SceneKind::kCar) {
    // The lane r(x2) with x2 = v t, drawn around the car's time.
    Marker lane = marker("lane", 0, Marker::LINE_STRIP, frame("world"));
    lane.scale.x = 0.03;
    color(lane, 0.1, 0.75, 0.2);
    const double dt = 0.05;
    const double t0 = std::max(0.0, t_ - lane_behind_), t1 = std::min(sim_.horizon, t_ + lane_ahead_);
    for (double t = t0; t <= t1 + 1e-9; t += dt) lane.points.push_back(point(car_v_ * t, reference_.sample(t).r(0)));
    if (lane.points.size() >= 2) a.markers.push_back(lane);
  } else if (plant_type_ == "two_link" && r_.size() == 2) {
    viz::Point2 elbow, tip;
    viz::twoLinkKinematics(r_(0), r_(1), link_l_, elbow, tip);
    Marker target = marker("target", 0, Marker::SPHERE, frame("world"));
    target.scale.x = target.scale.y = target.scale.z = 0.05;
    target.pose.position = point(tip.x, tip.y, 0.02);
    color(target, 0.1, 0.75, 0.2, 0.6);
    a.markers.push_back(target);
  } else if (kind_ == viz::SceneKind::kUrdf && have_state_ && r_.size()) {
    // Ghosts of the reference: where the output body should be.
    for (int i = 0; i < r_.size(); ++i) {
      Marker g = marker("reference", i, Marker::CUBE, frame("world"));
      g.scale.x = g.scale.y = g.scale.z = 0.18;
      color(g, 0.1, 0.75, 0.2, 0.35);
      if (plant_type_ == "coupled_carts") {
        g.pose.position = point(r_(i) + (i == 1 ? 0.6 : 0.0), 0.0);
      } else if (plant_type_ == "two_inertia") {
        g.pose.position = point(r_(i) + (load_side_ ? 0.5 : 0.0), 0.0);
      } else {  // dc_servo: an arrow at the reference angle
        g.type = Marker::ARROW;
        g.scale.x = 0.22;
        g.scale.y = g.scale.z = 0.02;
        g.pose.position = point(0.0, 0.0, 0.03);
        g.pose.orientation = yawQuaternion(r_(i));
      }
      a.markers.push_back(g);
    }
  }
}

void VisualizerNode::addTrailMarkers(MarkerArray& a) const {
  if (wpath_.size() >= 2) {  // the car: the path the loop tracks, w = W r over x2 = v t
    Marker w = marker("desired", 0, Marker::LINE_STRIP, frame("world"));
    w.scale.x = 0.012;
    color(w, 0.95, 0.85, 0.3, 0.8);
    for (const auto& p : wpath_) w.points.push_back(point(p.x, p.y, 0.005));
    a.markers.push_back(w);
  }
  if (trail_.size() < 2) return;
  Marker line = marker("trail", 0, Marker::LINE_STRIP, frame("world"));
  line.scale.x = 0.015;
  color(line, 0.15, 0.35, 0.95);
  for (const auto& p : trail_) line.points.push_back(point(p.x, p.y, 0.01));
  a.markers.push_back(line);
  Marker marks = marker("trail_marks", 0, Marker::SPHERE_LIST, frame("world"));
  marks.scale.x = marks.scale.y = marks.scale.z = kind_ == viz::SceneKind::kCar ? 0.05 : 0.01;
  color(marks, 0.05, 0.15, 0.6);
  for (const auto& p : marks_) marks.points.push_back(point(p.x, p.y, 0.01));
  if (!marks.points.empty()) a.markers.push_back(marks);
}

void VisualizerNode::addText(MarkerArray& a) const {
  Marker t = marker("text", 0, Marker::TEXT_VIEW_FACING, kind_ == viz::SceneKind::kCar ? frame("car") : frame("world"));
  t.pose.position.z = 0.45;
  t.scale.z = 0.12;
  color(t, 0.95, 0.95, 0.95);
  char buf[200];
  const std::string law = law_.empty() ? "-" : law_ + (gain_type_.empty() ? "" : " (" + gain_type_ + ")");
  if (rms_e_ >= 0.0)
    std::snprintf(buf, sizeof buf, "%s: %s  step %llu  t = %.2f s  RMS(w - y) = %.3g", prefix_.c_str(), law.c_str(),
                  step_, t_, rms_e_);
  else
    std::snprintf(buf, sizeof buf, "%s: %s  step %llu  t = %.2f s", prefix_.c_str(), law.c_str(), step_, t_);
  t.text = buf;
  a.markers.push_back(t);
}

void VisualizerNode::publishMarkers() {
  MarkerArray a;
  addBody(a);
  addReferencePath(a);
  addTrailMarkers(a);
  addText(a);
  // Stamp 0: rviz draws markers with the latest transform (the car's frame moves every step).
  markers_pub_.publish(a);
  dirty_ = false;
  last_markers_ = ros::WallTime::now();
}

}  // namespace graph
}  // namespace fel
