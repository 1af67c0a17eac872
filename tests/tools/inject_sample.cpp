// Test tool: publishes one hand-made FieldSample into a run, as a misbehaving or
// foreign node would, to show that consumers reject malformed samples.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <sstream>
#include <thread>

#include "partita/coupling/dds_session.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Publish one field sample into a Partita run"};
  partita::DdsOptions dds;
  std::string topic, mesh, producer, values_text;
  unsigned step = 0, iteration = 0, components = 6;
  double time = 0.0;
  int min_readers = 1;
  app.add_option("--run-id", dds.run_id)->required();
  app.add_option("--topic", topic)->required();
  app.add_option("--mesh", mesh)->required();
  app.add_option("--producer", producer)->required();
  app.add_option("--step", step);
  app.add_option("--iteration", iteration);
  app.add_option("--time", time);
  app.add_option("--components", components);
  app.add_option("--values", values_text, "comma-separated values; 'nan' and 'inf' allowed")->required();
  app.add_option("--readers", min_readers, "wait until this many readers matched");
  CLI11_PARSE(app, argc, argv);

  std::vector<double> values;
  std::stringstream ss(values_text);
  for (std::string item; std::getline(ss, item, ',');) values.push_back(std::stod(item));

  partita::Session session(dds, "injector");
  auto writer = session.writer<partita::contract::FieldSample>(topic, partita::TopicKind::Stream);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (writer.matched() < min_readers) {
    if (std::chrono::steady_clock::now() > deadline) {
      spdlog::error("injector: no reader of {} in run {}", topic, dds.run_id);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  partita::contract::FieldSample s;
  s.tag().run_id(dds.run_id);
  s.tag().step(step);
  s.tag().iteration(iteration);
  s.tag().time(time);
  s.producer(producer);
  s.mesh_id(mesh);
  s.components(components);
  s.values(values);
  writer.write(s);
  // Stay until the sample is acknowledged, then leave.
  writer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  spdlog::info("injector: published {} values on {} mesh '{}' tagged step {} iteration {}", values.size(), topic,
               mesh, step, iteration);
  return 0;
}
