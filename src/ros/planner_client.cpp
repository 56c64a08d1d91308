#include "ascent_planner/ros/planner_client.h"

#include <algorithm>
#include <exception>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/ros/flight_conversions.h"

namespace ascent_planner {

PlannerClient::PlannerClient(ros::NodeHandle& nh, const Settings& settings) : settings_(settings) {
  client_ = nh.serviceClient<PlanAscent>(settings_.service);
  plan_sub_ = nh.subscribe(settings_.plan_topic, 2, &PlannerClient::onPlan, this);
  wind_pub_ = nh.advertise<WindProfile>(settings_.wind_topic, 1, true);
}

void PlannerClient::publishWindProfile(const WindProfile& m) {
  wind_pub_.publish(m);
  profile_published_ = true;
}

PlannerClient::~PlannerClient() {
  if (worker_.joinable()) worker_.join();  // a service call returns when the planner or the master goes away
}

std::string PlannerClient::key(const PlanTrajectory& m) {
  return std::to_string(m.header.stamp.toNSec()) + "/" + std::to_string(m.time_from_start.size()) + "/" +
         std::to_string(m.time_from_start.empty() ? 0.0 : m.time_from_start.back());
}

bool PlannerClient::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_;
}

bool PlannerClient::request(const ReplanRequest& r, const std::string& wind_file, bool hold_wind,
                            double airspace_margin_m) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_) return false;
    running_ = true;
    answer_.reset();
  }
  if (worker_.joinable()) worker_.join();
  PlanAscent srv;
  srv.request.scenario = settings_.scenario;
  srv.request.nodes = -1;  // the planner node's defaults for nodes (a replan: its plan's mesh) and steps
  srv.request.max_solve_time = settings_.max_solve_time_s;
  // PlanAscent's wind: a file the planner reads, its ~wind_profile ('current') or the scenario's ("").
  srv.request.wind = !wind_file.empty() ? "file:" + wind_file : profile_published_ ? "current" : "";
  srv.request.hold_wind = hold_wind;
  srv.request.airspace_margin = airspace_margin_m;
  srv.request.use_initial_state = true;
  const State& x = r.initial_state;
  srv.request.initial_speed = x(kSpeed);
  srv.request.initial_gamma = x(kGamma);
  srv.request.initial_heading = x(kHeading);
  srv.request.initial_north = x(kNorth);
  srv.request.initial_east = x(kEast);
  srv.request.initial_altitude = x(kAltitude);
  worker_ = std::thread([this, srv, id = r.id]() mutable {
    Answer a;
    a.id = id;
    if (!client_.waitForExistence(ros::Duration(settings_.wait_for_service_s))) {
      a.message = settings_.service + " is not available";
    } else if (!client_.call(srv)) {
      a.message = settings_.service + " call failed (planner gone?)";
    } else {
      a.success = srv.response.success;
      a.message = srv.response.status_text + ": " + srv.response.message;
      if (a.success) {
        try {
          a.plan = flight_conversions::toTrajectory(srv.response.trajectory);
        } catch (const std::exception& e) {
          a.success = false;
          a.message = std::string("plan rejected: ") + e.what();
        }
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (srv.response.success) {
      own_keys_.push_back(key(srv.response.trajectory));
      if (own_keys_.size() > 8) own_keys_.pop_front();
    }
    answer_ = std::move(a);
    running_ = false;
  });
  return true;
}

std::optional<PlannerClient::Answer> PlannerClient::takeAnswer() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ || !answer_) return std::nullopt;
  std::optional<Answer> a = std::move(answer_);
  answer_.reset();
  return a;
}

void PlannerClient::onPlan(const PlanTrajectory::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  topic_plans_.push_back(m);
  if (topic_plans_.size() > 4) topic_plans_.pop_front();
}

std::optional<PlannerClient::TopicPlan> PlannerClient::takeTopicPlan() {
  PlanTrajectory::ConstPtr m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // While our own request runs, its echo may already be here: decide once the answer is in.
    while (!running_ && !topic_plans_.empty()) {
      PlanTrajectory::ConstPtr front = topic_plans_.front();
      topic_plans_.pop_front();
      if (std::find(own_keys_.begin(), own_keys_.end(), key(*front)) == own_keys_.end()) {
        m = front;
        break;
      }
    }
  }
  if (!m) return std::nullopt;
  TopicPlan p;
  p.plan = flight_conversions::toTrajectory(*m);  // throws for arrays of different lengths
  p.start_time_s = m->header.stamp.toSec();
  p.scenario = m->scenario;
  return p;
}

}  // namespace ascent_planner
