#include "covey/algos/networked/team_archive.h"

namespace covey::algos {

void save_tensor(torch::serialize::OutputArchive& a, const std::string& name, const torch::Tensor& t) {
  a.write(name + "/defined", torch::tensor(t.defined() ? 1 : 0));
  if (t.defined()) a.write(name, t);
}
torch::Tensor load_tensor(torch::serialize::InputArchive& a, const std::string& name) {
  torch::Tensor defined;
  a.read(name + "/defined", defined);
  if (defined.item<int64_t>() == 0) return {};
  torch::Tensor t;
  a.read(name, t);
  return t;
}

// Every tensor of an ActingState (its channels save themselves).
template <typename Archive, typename State, typename Visit>
void visit_acting_state(Archive& archive, State& s, Visit visit) {
  visit(archive, "h", s.h);
  visit(archive, "c", s.c);
  visit(archive, "h_msg", s.h_msg);
  visit(archive, "fingerprint", s.fingerprint);
  visit(archive, "start", s.start);
}

void save_acting_state(torch::serialize::OutputArchive& archive, const ActingState& s) {
  visit_acting_state(archive, s, [](auto& a, const std::string& name, const torch::Tensor& x) { save_tensor(a, name, x); });
  s.messages->save(archive, "messages");
  s.fingerprints->save(archive, "fingerprints");
  s.actions->save(archive, "actions");
}

void load_acting_state(torch::serialize::InputArchive& archive, ActingState& s, torch::Device device) {
  visit_acting_state(archive, s, [&](auto& a, const std::string& name, torch::Tensor& x) {
    x = load_tensor(a, name);
    if (x.defined()) x = x.to(device);
  });
  s.messages->load(archive, "messages");
  s.fingerprints->load(archive, "fingerprints");
  s.actions->load(archive, "actions");
}

// Every tensor of a TeamStep, under "step/<name>".
template <typename Archive, typename Visit>
void visit_step(Archive& archive, TeamStep& t, Visit visit) {
  visit(archive, "step/h0", t.h0);
  visit(archive, "step/c0", t.c0);
  visit(archive, "step/h_msg0", t.h_msg0);
  visit(archive, "step/start", t.start);
  visit(archive, "step/obs", t.obs);
  visit(archive, "step/fp_received", t.fp_received);
  visit(archive, "step/own_fp", t.own_fp);
  visit(archive, "step/actions_received", t.actions_received);
  visit(archive, "step/probs", t.probs);
  visit(archive, "step/actions", t.actions);
  visit(archive, "step/value", t.value);
  visit(archive, "step/h", t.h);
  visit(archive, "step/c", t.c);
  visit(archive, "step/draw/noise", t.message_draw.noise);
  visit(archive, "step/draw/arrived", t.message_draw.arrived);
  visit(archive, "step/draw/kept", t.message_draw.kept);
  visit(archive, "step/draw/restart", t.message_draw.restart);
}

void save_step(torch::serialize::OutputArchive& archive, TeamStep t) {
  visit_step(archive, t, [](auto& a, const std::string& name, torch::Tensor& x) { save_tensor(a, name, x); });
  archive.write("step/messages0", torch::tensor(t.messages0 ? 1 : 0));
  if (t.messages0) {
    save_tensor(archive, "step/messages0/last", t.messages0->last);
    archive.write("step/messages0/count", torch::tensor(static_cast<int64_t>(t.messages0->in_flight.size())));
    for (size_t q = 0; q < t.messages0->in_flight.size(); ++q) {
      archive.write("step/messages0/in_flight/" + std::to_string(q), t.messages0->in_flight[q]);
    }
  }
}

TeamStep load_step(torch::serialize::InputArchive& archive) {
  TeamStep t;
  visit_step(archive, t, [](auto& a, const std::string& name, torch::Tensor& x) { x = load_tensor(a, name); });
  torch::Tensor has, count;
  archive.read("step/messages0", has);
  if (has.item<int64_t>()) {
    nn::ChannelState m;
    m.last = load_tensor(archive, "step/messages0/last");
    archive.read("step/messages0/count", count);
    for (int64_t q = 0; q < count.item<int64_t>(); ++q) {
      torch::Tensor x;
      archive.read("step/messages0/in_flight/" + std::to_string(q), x);
      m.in_flight.push_back(x);
    }
    t.messages0 = m;
  }
  return t;
}

}  // namespace covey::algos
