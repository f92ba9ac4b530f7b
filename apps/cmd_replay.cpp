// gaitlab replay: walks replayed in 3-D in one self-contained HTML page (robots/steve/replay).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"
#include "robots/steve/replay.hpp"
#include "robots/steve/walk_record.hpp"

namespace {
struct Args {
  gaitlab::cli::WalkOptions walk;
  std::vector<std::string> params;
  std::string run;
  std::vector<std::size_t> members;
  bool preset = false;
  std::string out;
  bool force = false;
  double spacing = 0.6;
  bool json = false;
};

// One walk to replay: where its parameters come from.
struct Source {
  std::string label;
  std::string params_file;  // "" = the gait's preset
  std::string gait;         // preset walks: the gait
  std::string flag;         // names the source in messages
  const gaitlab::FrontMember* member = nullptr;
};

gaitlab::cli::Register reg{
    "replay",
    "Replay walks in 3-D: writes one self-contained HTML page (three.js inlined, works offline) "
    "showing STEVE's links from the URDF, feet coloured by contact, the support polygon and the "
    "centre of mass, the commanded direction and path, and the body's path; play/pause, time "
    "scrubber, speed, camera orbit and follow. Walks: the --gait preset when no --params or "
    "--run is given; each --params FILE; each --member K of --run DIR (front.csv row K, from "
    "DIR/front/<row>.toml, e.g. front/003.toml); --preset adds the untrained preset of each gait "
    "shown. The walk options apply to every walk, as in `gaitlab walk`. Open FILE#t=5 to show "
    "t = 5 s, paused",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      gaitlab::cli::add_walk_options(app, a->walk);
      app.add_option("--params", a->params,
                     "Walk parameters file (TOML), over its gait's preset; repeat for more walks")
          ->check(gaitlab::cli::regular_file())
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      app.add_option("--run", a->run, "An optimisation run folder (gaitlab optimise --out DIR)");
      app.add_option("--member", a->members,
                     "Row of DIR/front.csv to replay (0 = its first data row); repeatable")
          ->check(gaitlab::cli::count_in(0, gaitlab::cli::kMaxFrontPoints))
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      app.add_flag("--preset", a->preset,
                   "Also replay the untrained preset of each gait shown, first");
      gaitlab::cli::add_out(app, a->out, "The HTML page to write");
      app.add_flag("--force", a->force, "Replace an existing --out file");
      app.add_option("--spacing", a->spacing, "Distance between walks drawn side by side, m")
          ->check(gaitlab::cli::real_in(0, 100, "m"))
          ->capture_default_str();
      gaitlab::cli::add_json(app, a->json, "Each walk's figures as JSON on stdout");
      app.callback([a] {
        using namespace gaitlab;
        cli::check_walk_options(a->walk);
        if (!a->members.empty() && a->run.empty())
          throw InputError("--member needs --run DIR (the run folder whose front it indexes)");
        if (!a->run.empty() && a->members.empty())
          throw InputError("--run '" + a->run + "' needs --member K (a row of its front.csv)");
        if (!a->run.empty() && !std::filesystem::is_directory(a->run))
          throw InputError("--run '" + a->run + "' is not a folder");
        check_output_file(a->out, "--out", a->force);
        std::vector<FrontMember> members;
        for (std::size_t k : a->members) {
          try {
            members.push_back(read_front_member(a->run, k));
          } catch (const InputError& e) {
            throw InputError("--member " + std::to_string(k) + ": " + e.what());
          }
        }
        // Missing three.js is found before any walk runs.
        const char* three_dir = std::getenv("GAITLAB_THREE_DIR");
        const steve::ReplayAssets assets =
            steve::load_replay_assets(three_dir ? three_dir : "/usr/share/javascript/three");
        steve::RobotOptions ro;
        ro.urdf = a->walk.urdf;
        const auto robot = steve::Robot::load(ro);

        std::vector<Source> sources;
        for (auto& f : a->params)
          sources.push_back({std::filesystem::path(f).stem().string(), f, "", "--params", nullptr});
        for (auto& m : members)
          sources.push_back(
              {std::filesystem::path(a->run).filename().string() + " row " + std::to_string(m.row),
               m.point_file, "", "--member " + std::to_string(m.row), &m});
        // Parameters first, so a bad file is refused before anything runs.
        std::vector<steve::WalkParams> params;
        for (auto& s : sources)
          params.push_back(cli::walk_params(a->walk, *robot, s.params_file, s.flag));
        if (sources.empty()) {
          sources.push_back({a->walk.gait + " preset", "", a->walk.gait, "--gait", nullptr});
          params.push_back(cli::walk_params(a->walk, *robot, ""));
        } else if (a->preset) {
          std::vector<std::string> gaits;
          for (auto& p : params)
            if ((p.gait == "basic" || p.gait == "tripod") &&
                std::find(gaits.begin(), gaits.end(), p.gait) == gaits.end())
              gaits.push_back(p.gait);
          cli::WalkOptions preset = a->walk;
          for (auto it = gaits.rbegin(); it != gaits.rend(); ++it) {
            preset.gait = *it;
            sources.insert(sources.begin(), {*it + " preset", "", *it, "--preset", nullptr});
            params.insert(params.begin(), cli::walk_params(preset, *robot, ""));
          }
        }
        steve::RolloutOptions opt = cli::rollout_options(a->walk);
        opt.trace = true;
        std::vector<steve::ReplayWalk> walks;
        nlohmann::ordered_json report = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < sources.size(); ++i) {
          steve::ReplayWalk w;
          w.label = sources[i].label;
          w.params = params[i];
          w.result = steve::run_walk(*robot, params[i], opt);
          w.fields = steve::replay_fields(w.result);
          nlohmann::ordered_json j{{"label", w.label}, {"gait", w.params.gait}};
          if (!sources[i].params_file.empty()) j["params"] = sources[i].params_file;
          j.update(steve::walk_record(w.result));
          if (sources[i].member) {
            nlohmann::ordered_json row;
            for (auto& [name, v] : sources[i].member->values) row[name] = v;
            j["front_csv"] = row;
          }
          report.push_back(j);
          walks.push_back(std::move(w));
        }
        steve::ReplayOptions ropt;
        ropt.spacing = a->spacing;
        const std::string html = steve::replay_html(*robot, walks, assets, ropt);
        write_file_atomic(a->out, html);
        if (a->json) {
          std::cout << nlohmann::ordered_json{{"out", a->out},
                                              {"bytes", html.size()},
                                              {"walks", report}}
                           .dump()
                    << "\n";
          return;
        }
        std::printf("replay: %s (%.2f MB), %zu walk%s\n", a->out.c_str(), html.size() / 1e6,
                    walks.size(), walks.size() == 1 ? "" : "s");
        for (auto& w : walks)
          std::printf("  %s: %.2f s, speed %.4f m/s, slip %.3f, support %.3f%s%s\n",
                      w.label.c_str(), w.result.seconds, w.result.speed_mps, w.result.slip_ratio,
                      w.result.support_ratio,
                      w.result.feasible ? "" : ", FAILED: ", w.result.reason.c_str());
      });
    }};
}  // namespace
