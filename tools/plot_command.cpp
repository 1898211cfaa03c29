// `rlnav plot trajectory|timeseries|training|bars`, `rlnav video` and `rlnav metrics`: figures,
// episode videos and evaluation metrics from episode records (docs/records.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/render/from_records.h"
#include "rlnav/render/plots.h"
#include "rlnav/render/video.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

struct FigureOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::vector<std::string> labels;
  std::string title;
  int width = 1200;
  int height = 0;             // 0: 900, or for time series 160 per panel + 120 if that is more
  std::vector<int> episodes;  // records: which episodes of a run directory (empty: all)
};

struct PlotOptions : FigureOptions {
  std::vector<std::string> panels;   // timeseries
  double threshold = std::nan("");   // training
  std::vector<std::string> metrics;  // bars
};

struct VideoCommandOptions {
  std::string record;
  std::vector<int> episodes;  // of a run directory: the one to draw
  std::string out;
  double fps = 10.0;
  double speed = 1.0;
  double trail = 0.0;
};

struct MetricsCommandOptions {
  std::vector<std::string> records;
  std::vector<int> episodes;  // of a run directory (empty: all)
  std::string out;
  std::string robot;
  std::string markdown;
  std::string label;
};

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// The last non-empty component of `path` ("runs/sac/" -> "sac").
std::string BaseName(const fs::path& path) {
  fs::path p = path.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

void CheckOutput(const std::string& out, const std::string& extension) {
  const fs::path path(out);
  if (!extension.empty() && path.extension() != extension) {
    throw UsageError("--out: expected a " + extension + " file, got " + Quote(out));
  }
  const fs::path dir = path.parent_path();
  if (!dir.empty() && !fs::is_directory(dir)) {
    throw UsageError("--out: directory " + Quote(dir.string()) + " does not exist");
  }
  // A FIFO, a device or /dev/stdout is refused before the work, not after it.
  PrepareOutputFile(path);
}

// The --labels values split at every comma not escaped as "\,", which stands for a comma in a
// label (and "\\" for a backslash); the option may also be repeated.
std::vector<std::string> SplitLabels(const std::vector<std::string>& values) {
  std::vector<std::string> labels;
  for (const std::string& value : values) {
    std::string label;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const char c = value[i];
      if (c == '\\' && i + 1 < value.size() && (value[i + 1] == ',' || value[i + 1] == '\\')) {
        label += value[++i];
      } else if (c == ',') {
        labels.push_back(label);
        label.clear();
      } else {
        label += c;
      }
    }
    labels.push_back(label);
  }
  return labels;
}

// What the inputs of a figure are, for their default labels.
enum class InputKind {
  kRecords,  // record directories: their name ("ep003"; "<run>/ep003" if two runs share one)
  kMetrics,  // metrics.json files: their directory's name
  kFiles,    // other files (training logs): their name
};

// The legend label of every input: --labels, else render::PathLabels, one rule for all of them
// whatever their number (docs/records.md, "Commands").
std::vector<std::string> Labels(const FigureOptions& o, InputKind kind) {
  if (!o.labels.empty()) {
    const std::vector<std::string> labels = SplitLabels(o.labels);
    if (labels.size() != o.inputs.size()) {
      throw UsageError("--labels: expected one label per input (" +
                       std::to_string(o.inputs.size()) + "), got " + std::to_string(labels.size()));
    }
    return labels;
  }
  std::vector<fs::path> paths;
  for (const std::string& input : o.inputs) {
    fs::path p(input);
    if (kind == InputKind::kMetrics) p = fs::absolute(p).lexically_normal().parent_path();
    paths.push_back(p);
  }
  return render::PathLabels(paths, 1);
}

// The record directories `paths` name: a record directory itself, or every record of a run
// directory (episodes/epNNN; the records/epNNN of an eval before issue 28), or of those only the
// `episodes` given (their NNN). Throws UsageError naming a path that is neither, and an episode
// that a run directory does not hold.
std::vector<std::string> ExpandRunDirectories(const std::vector<std::string>& paths,
                                              const std::vector<int>& episodes) {
  std::vector<std::string> records;
  for (const std::string& p : paths) {
    const fs::path dir(p);
    if (fs::exists(dir / kEpisodeCsv) || !fs::is_directory(dir)) {
      if (!episodes.empty()) {
        throw UsageError("--episodes: " + Quote(p) +
                         " is one record, not a run directory (rlnav run or eval's --out)");
      }
      records.push_back(p);
      continue;
    }
    fs::path sub;
    for (const char* name : {"episodes", "records"}) {
      if (fs::exists(dir / name / "ep000" / kEpisodeCsv)) {
        sub = dir / name;
        break;
      }
    }
    if (sub.empty()) {
      throw UsageError(Quote(p) + " is neither a record directory (" + std::string(kEpisodeCsv) +
                       ", " + std::string(kRobotsCsv) + " and " + std::string(kObstaclesCsv) +
                       " inside) nor a run directory (episodes/ep000 or records/ep000 inside)");
    }
    std::vector<std::string> all;
    for (const fs::directory_entry& e : fs::directory_iterator(sub)) {
      const std::string name = e.path().filename().string();
      if (name.size() >= 4 && name.rfind("ep", 0) == 0 &&
          name.find_first_not_of("0123456789", 2) == std::string::npos &&
          fs::exists(e.path() / kEpisodeCsv)) {
        all.push_back(name);
      }
    }
    std::sort(all.begin(), all.end(), [](const std::string& a, const std::string& b) {
      return std::stol(a.substr(2)) < std::stol(b.substr(2));
    });
    if (episodes.empty()) {
      for (const std::string& name : all)
        records.push_back((sub / name).string());
      continue;
    }
    for (int i : episodes) {
      char name[32];
      std::snprintf(name, sizeof name, "ep%03d", i);
      if (i < 0 || std::find(all.begin(), all.end(), name) == all.end()) {
        throw UsageError("--episodes: " + Quote(p) + " holds episodes 0 to " +
                         std::to_string(static_cast<long>(all.size()) - 1) + ", not " +
                         std::to_string(i));
      }
      records.push_back((sub / name).string());
    }
  }
  return records;
}

// The files of the records a command reads, named "record 'ep0'" in messages.
std::vector<NamedFile> RecordFiles(const std::vector<std::string>& records) {
  std::vector<NamedFile> files;
  for (const std::string& record : records) {
    for (std::string_view name : {kEpisodeCsv, kRobotsCsv, kObstaclesCsv})
      files.push_back({"record " + Quote(record), fs::path(record) / name});
  }
  return files;
}

// The files a command reads as given (logs, metrics.json), named "input 'log.csv'" in messages.
std::vector<NamedFile> InputFiles(const std::vector<std::string>& paths) {
  std::vector<NamedFile> files;
  for (const std::string& path : paths)
    files.push_back({"input " + Quote(path), path});
  return files;
}

std::vector<EpisodeRecord> ReadRecords(const std::vector<std::string>& paths) {
  std::vector<EpisodeRecord> records;
  for (const std::string& p : paths) {
    if (!fs::is_directory(p)) {
      throw UsageError(Quote(p) + " is not a record directory (expected " +
                       std::string(kEpisodeCsv) + ", " + std::string(kRobotsCsv) + " and " +
                       std::string(kObstaclesCsv) + " inside)");
    }
    records.push_back(ReadEpisodeRecord(p));
  }
  return records;
}

render::Style FigureStyle(const FigureOptions& o, int default_height = 900) {
  const int height = o.height == 0 ? default_height : o.height;
  if (o.width < 200 || height < 150) {
    throw UsageError("--width x --height: expected at least 200 x 150, got " +
                     std::to_string(o.width) + " x " + std::to_string(height));
  }
  render::Style style;
  style.width_px = o.width;
  style.height_px = height;
  return style;
}

void RunTrajectory(const PlotOptions& given) {
  PlotOptions o = given;
  o.inputs = ExpandRunDirectories(given.inputs, given.episodes);
  CheckOutput(o.out, ".png");
  CheckDistinctFiles(RecordFiles(o.inputs), {{"--out", o.out}});
  const render::Style style = FigureStyle(o);
  const std::vector<EpisodeRecord> records = ReadRecords(o.inputs);
  const std::vector<std::string> labels = Labels(o, InputKind::kRecords);
  render::Scene scene = render::SceneFromRecords(records, labels);
  scene.title = o.title;
  render::WritePng(render::DrawTrajectoryPlot(scene, style).image, o.out);
}

void RunTimeSeries(const PlotOptions& given) {
  PlotOptions o = given;
  o.inputs = ExpandRunDirectories(given.inputs, given.episodes);
  CheckOutput(o.out, ".png");
  CheckDistinctFiles(RecordFiles(o.inputs), {{"--out", o.out}});
  std::vector<render::Quantity> panels;
  for (const std::string& name : o.panels) {
    try {
      panels.push_back(render::ParseQuantity(name));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--panels: ") + e.what());
    }
  }
  const std::vector<EpisodeRecord> records = ReadRecords(o.inputs);
  const std::vector<std::string> labels = Labels(o, InputKind::kRecords);
  render::TimeSeriesPlot plot = render::TimeSeriesFromRecords(records, labels, panels);
  plot.title = o.title;
  const int rows = static_cast<int>(plot.panels.size());
  const render::Style style = FigureStyle(o, std::max(900, 160 * rows + 120));
  render::WritePng(render::DrawTimeSeries(plot, style).image, o.out);
}

// Several training logs are drawn one under the other in a single image.
void RunTraining(const PlotOptions& o) {
  CheckOutput(o.out, ".png");
  CheckDistinctFiles(InputFiles(o.inputs), {{"--out", o.out}});
  const render::Style style = FigureStyle(o);
  const std::vector<std::string> labels = Labels(o, InputKind::kFiles);
  render::Image stacked;
  for (std::size_t i = 0; i < o.inputs.size(); ++i) {
    std::string title = o.title;
    if (o.inputs.size() > 1 || title.empty()) {
      if (!title.empty()) title += ": ";
      title += labels[i];
    }
    const render::TrainingLog log = render::ReadTrainingLogCsv(o.inputs[i], o.threshold, title);
    const render::Image image = render::DrawTrainingCurve(log, style).image;
    if (stacked.rgb.empty()) {
      stacked.width = image.width;
    }
    stacked.height += image.height;
    stacked.rgb.insert(stacked.rgb.end(), image.rgb.begin(), image.rgb.end());
  }
  render::WritePng(stacked, o.out);
}

void RunBars(const PlotOptions& o) {
  CheckOutput(o.out, ".png");
  CheckDistinctFiles(InputFiles(o.inputs), {{"--out", o.out}});
  const render::Style style = FigureStyle(o);
  if (o.metrics.empty()) throw UsageError("--metric: expected at least one metric name");
  for (const std::string& m : o.metrics) {
    try {
      render::MetricPanel(m);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--metric: ") + e.what());
    }
  }
  const std::vector<std::string> labels = Labels(o, InputKind::kMetrics);
  std::vector<LabeledMetrics> metrics;
  for (std::size_t i = 0; i < o.inputs.size(); ++i)
    metrics.push_back({labels[i], ReadMetricsJson(o.inputs[i])});
  render::BarChart chart = render::BarChartFromMetrics(metrics, o.metrics);
  chart.title = o.title;
  render::WritePng(render::DrawBarChart(chart, style).image, o.out);
}

void RunVideo(const VideoCommandOptions& given) {
  VideoCommandOptions o = given;
  const std::vector<std::string> chosen = ExpandRunDirectories({given.record}, given.episodes);
  if (chosen.size() != 1) {
    throw UsageError(Quote(given.record) + " holds " + std::to_string(chosen.size()) +
                     " episodes: choose one with --episodes N");
  }
  o.record = chosen[0];
  CheckOutput(o.out, "");
  CheckDistinctFiles(RecordFiles({o.record}), {{"--out", o.out}});
  if (!(o.fps > 0.0 && o.fps <= render::kMaxVideoFps)) {
    throw UsageError("--fps: expected 0 < fps <= " + Number(render::kMaxVideoFps) + ", got " +
                     Number(o.fps));
  }
  if (!(o.speed > 0.0 && std::isfinite(o.speed))) {
    throw UsageError("--speed: expected a finite value > 0, got " + Number(o.speed));
  }
  if (!(o.trail >= 0.0)) {
    throw UsageError("--trail: expected a value >= 0, got " + Number(o.trail));
  }
  const std::vector<EpisodeRecord> records = ReadRecords({o.record});
  const std::vector<std::string> labels = render::PathLabels(std::vector<fs::path>{o.record}, 1);
  const render::Scene scene = render::SceneFromRecords(records, labels);
  // The scene is the record's (ReadEpisodeRecord refuses what cannot be drawn); only what is left,
  // the frame count, is the flags' (a record with a box of size 0 was blamed on --fps).
  render::ValidateScene(scene);
  render::VideoOptions options;
  options.fps = o.fps;
  options.playback_speed = o.speed;
  options.trail_s = o.trail;
  try {
    render::VideoFrameCount(scene, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--fps, --speed: ") + e.what());
  }
  const render::VideoInfo info = render::WriteEpisodeVideo(scene, o.out, options);
  std::cout << o.out << ": " << info.frames << " frames, " << info.duration_s << " s\n";
}

void RunMetrics(const MetricsCommandOptions& given) {
  MetricsCommandOptions o = given;
  o.records = ExpandRunDirectories(given.records, given.episodes);
  CheckOutput(o.out, ".json");
  if (!o.markdown.empty()) CheckOutput(o.markdown, ".md");
  CheckDistinctFiles(RecordFiles(o.records), {{"--out", o.out}, {"--markdown", o.markdown}});
  const std::vector<EpisodeRecord> records = ReadRecords(o.records);
  // The metrics of different env kinds mean different things (a follower's success is its
  // formation's): one row aggregates one kind.
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].env != records[0].env) {
      throw UsageError("records " + Quote(o.records[0]) + " (env " + Quote(records[0].env) +
                       ") and " + Quote(o.records[i]) + " (env " + Quote(records[i].env) +
                       ") are of different env kinds; aggregate the records of one kind at a "
                       "time");
    }
  }
  std::vector<EpisodeMetrics> episodes;
  for (const EpisodeRecord& r : records)
    episodes.push_back(ComputeEpisodeMetrics(r));
  const AggregateMetrics aggregate = Aggregate(episodes, o.robot);
  WriteMetricsJson(aggregate, o.out);
  std::string label = o.label;
  if (label.empty())
    label = o.robot.empty() ? BaseName(fs::absolute(o.out).parent_path()) : o.robot;
  const std::vector<LabeledMetrics> rows{{label, aggregate}};
  const std::string table = MetricsMarkdownTable(rows);
  if (!o.markdown.empty()) {
    WriteFileAtomically(o.markdown, table);
  }
  std::cout << table;
}

void AddFigureOptions(CLI::App* cmd, FigureOptions* o, const std::string& inputs,
                      const std::string& what) {
  cmd->add_option(inputs, o->inputs, what)->required();
  cmd->add_option("--out", o->out, "FILE.png to write (atomically)")->required();
  cmd->add_option("--labels", o->labels,
                  "legend label per input, comma-separated or repeated; '\\,' is a comma in a "
                  "label (default: its directory name; every record's run/name if two would "
                  "share one)");
  cmd->add_option("--title", o->title, "figure title");
  cmd->add_option("--width", o->width, "figure width, pixels (default 1200)");
  cmd->add_option("--height", o->height,
                  "figure height, pixels (default 900; time series: 160 a panel + 120 if more)");
}

}  // namespace

void RegisterPlot(CLI::App& app) {
  auto* plot = app.add_subcommand("plot",
                                  "Draw a figure of episode records, training logs or "
                                  "metrics to a PNG (docs/records.md)");
  plot->require_subcommand(1);

  auto trajectory = std::make_shared<PlotOptions>();
  auto* t = plot->add_subcommand(
      "trajectory", "Trajectory plot (Fig. 5.4, 5.8, 5.12, 5.16) of one or more episode records");
  AddFigureOptions(t, trajectory.get(), "records",
                   "RECORD directories, or run directories of rlnav run/eval (all their episodes, "
                   "or --episodes)");
  t->add_option("--episodes", trajectory->episodes,
                "of a run directory: these episodes only, e.g. 1,3 (their epNNN)")
      ->delimiter(',');
  t->callback([trajectory] { RunTrajectory(*trajectory); });

  auto series = std::make_shared<PlotOptions>();
  auto* s = plot->add_subcommand(
      "timeseries", "Stacked time series (Fig. 5.9, 5.10, 5.13, 5.14, 5.17, 5.18) of records");
  AddFigureOptions(s, series.get(), "records", "RECORD or run directories (as for trajectory)");
  s->add_option("--episodes", series->episodes, "of a run directory: these episodes only")
      ->delimiter(',');
  s->add_option("--panels", series->panels,
                "comma-separated quantities: x,y,theta,v,omega,x_rel,y_rel,theta_rel (default: "
                "x,y,theta,v,omega, plus the relative errors if a record has a follower)")
      ->delimiter(',');
  s->callback([series] { RunTimeSeries(*series); });

  auto training = std::make_shared<PlotOptions>();
  auto* tr = plot->add_subcommand(
      "training", "Training curve (Fig. 5.1-5.3, 5.7, 5.11); several logs are stacked");
  AddFigureOptions(tr, training.get(), "logs",
                   "LOG.csv files (episode,reward,running_average,eval_score,q0)");
  tr->add_option("--threshold", training->threshold, "stopping threshold drawn dashed");
  tr->callback([training] { RunTraining(*training); });

  auto bars = std::make_shared<PlotOptions>();
  auto* b = plot->add_subcommand("bars",
                                 "Bar chart (Fig. 5.5) of metrics.json files, one bar "
                                 "per file, one panel per --metric");
  AddFigureOptions(b, bars.get(), "metrics",
                   "metrics.json files (labelled by their directory name by default)");
  b->add_option("--metric", bars->metrics, "metric key, e.g. settling_time_mean (repeatable)")
      ->required();
  b->callback([bars] { RunBars(*bars); });
}

void RegisterVideo(CLI::App& app) {
  auto o = std::make_shared<VideoCommandOptions>();
  auto* cmd = app.add_subcommand(
      "video", "Episode video of a record: .avi (MJPG) or .mp4, one frame per 1/fps s of video");
  cmd->add_option("record", o->record, "RECORD directory, or a run directory with --episodes N")
      ->required();
  cmd->add_option("--episodes", o->episodes, "of a run directory: the episode to draw");
  cmd->add_option("--out", o->out, "FILE.avi or FILE.mp4 to write (atomically)")->required();
  cmd->add_option("--fps", o->fps, "frames per second, at most 240 (default 10)");
  cmd->add_option("--speed", o->speed, "simulated seconds per video second (default 1)");
  cmd->add_option("--trail", o->trail, "trail length, s (default 0: the whole past)");
  cmd->callback([o] { RunVideo(*o); });
}

void RegisterMetrics(CLI::App& app) {
  auto o = std::make_shared<MetricsCommandOptions>();
  auto* cmd = app.add_subcommand(
      "metrics",
      "Aggregate metrics (Tables 5.1-5.5) of episode records to metrics.json, and "
      "print them as a markdown table");
  cmd->add_option("records", o->records,
                  "RECORD directories, or run directories of rlnav run/eval (all their episodes, "
                  "or --episodes)")
      ->required();
  cmd->add_option("--episodes", o->episodes, "of a run directory: these episodes only, e.g. 1,3")
      ->delimiter(',');
  cmd->add_option("--out", o->out, "metrics.json to write (atomically)")->required();
  cmd->add_option("--robot", o->robot, "robot to aggregate (default: each record's only agent)");
  cmd->add_option("--markdown", o->markdown, "also write the table to this .md file");
  cmd->add_option("--label", o->label,
                  "row label of the table (default: --robot, else the --out directory name)");
  cmd->callback([o] { RunMetrics(*o); });
}

}  // namespace rlnav::tools
