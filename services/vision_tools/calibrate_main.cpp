// tp-calibrate — calibrate the overhead camera from chessboard images.
//
//   tp-calibrate --board 9x6 --square-m 0.025 --out camera.yaml images/ [more.png ...]
//
// Finds the board in every image (a folder is read for .png .jpg .jpeg .bmp .tif .tiff .pgm
// .ppm, sorted by name), runs cv::calibrateCamera and writes the result in OpenCV's calibration
// file format. Exit status: 0 written, 1 calibration failed (too few boards, RMS too large, ...),
// 2 bad command line.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli/cli.hpp"
#include "vision/calibrate.hpp"
#include "vision/calibration.hpp"
#include "vision/types.hpp"

namespace fs = std::filesystem;
namespace tv = tp::vision;

namespace {

void usage(std::ostream& o) {
  o << "usage: tp-calibrate --board COLSxROWS --square-m METRES --out FILE [options] "
       "IMAGE|FOLDER...\n"
       "  --board COLSxROWS  inner corners of the chessboard, e.g. 9x6\n"
       "  --square-m M       edge of one square [m]\n"
       "  --out FILE         calibration file to write (.yaml, .yml, .xml or .json)\n"
       "  --min-views N      boards needed (default 6)\n"
       "  --max-rms PX       largest acceptable RMS reprojection error (default 2.0)\n"
       "  --k3               also estimate k3 (wide lenses, many views)\n"
       "  --no-tangential    fix p1 = p2 = 0\n";
}

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" ||
         e == ".pgm" || e == ".ppm";
}

struct Args {
  tv::ChessboardSpec board;
  tv::CalibrateOptions options;
  std::string out;
  std::vector<std::string> inputs;
  bool have_board = false, have_square = false;
};

bool parse(int argc, char** argv, Args* a, std::string* err) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        throw std::invalid_argument(k + " needs a value");
      }
      return argv[++i];
    };
    try {
      if (k == "--board") {
        const std::string v = value();
        const auto x = v.find('x');
        if (x == std::string::npos) {
          throw std::invalid_argument("--board wants COLSxROWS");
        }
        a->board.inner_cols = std::stoi(v.substr(0, x));
        a->board.inner_rows = std::stoi(v.substr(x + 1));
        a->have_board = true;
      } else if (k == "--square-m") {
        a->board.square_m = std::stod(value());
        a->have_square = true;
      } else if (k == "--out") {
        a->out = value();
      } else if (k == "--min-views") {
        a->options.min_views = std::stoi(value());
      } else if (k == "--max-rms") {
        a->options.max_rms_px = std::stod(value());
      } else if (k == "--k3") {
        a->options.fix_k3 = false;
      } else if (k == "--no-tangential") {
        a->options.fix_tangential = true;
      } else if (k == "-h" || k == "--help") {
        *err = "";
        return false;
      } else if (!k.empty() && k[0] == '-') {
        *err = "unknown option " + k;
        return false;
      } else {
        a->inputs.push_back(k);
      }
    } catch (const std::exception& e) {
      *err = k + ": " + e.what();
      return false;
    }
  }
  if (!a->have_board || !a->have_square || a->out.empty() || a->inputs.empty()) {
    *err = "--board, --square-m, --out and at least one image or folder are required";
    return false;
  }
  if (a->options.min_views < 3) {
    *err = "--min-views must be at least 3";
    return false;
  }
  return true;
}

int run(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--version") {
      std::cout << tp::cli::version_line("tp-calibrate") << "\n";
      return tp::cli::kExitOk;
    }
  }
  Args a;
  std::string err;
  if (!parse(argc, argv, &a, &err)) {
    if (!err.empty()) {
      std::cerr << "tp-calibrate: " << err << "\n";
    }
    usage(err.empty() ? std::cout : std::cerr);
    return err.empty() ? 0 : 2;
  }
  std::vector<std::string> files;
  for (const auto& in : a.inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in)) {
        if (e.is_regular_file() && is_image(e.path())) {
          found.push_back(e.path().string());
        }
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) {
        std::cerr << "tp-calibrate: no images in " << in << "\n";
      }
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(in, ec)) {
      files.push_back(in);
    } else {
      std::cerr << "tp-calibrate: " << in << ": no such file or folder\n";
      return 2;
    }
  }
  std::vector<cv::Mat> images;
  for (const auto& f : files) {
    cv::Mat im = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (im.empty()) {
      std::cerr << "tp-calibrate: " << f << ": not a readable image\n";
      return 1;
    }
    images.push_back(im);
  }
  try {
    const tv::CalibrationRun run = tv::calibrate_from_images(images, a.board, a.options);
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::cout << (run.board_found[i] ? "  board  " : "  --     ") << files[i] << "\n";
    }
    tv::CalibrationInfo info;
    info.views = run.views_used;
    info.board_cols = a.board.inner_cols;
    info.board_rows = a.board.inner_rows;
    info.square_m = a.board.square_m;
    info.rms_reprojection_px = run.rms_px;
    tv::save_calibration(a.out, run.calibration, info);
    const auto& c = run.calibration;
    std::printf("%d of %zu views used; RMS reprojection error %.3f px\n", run.views_used,
                files.size(), run.rms_px);
    std::printf("image %dx%d  fx %.2f  fy %.2f  cx %.2f  cy %.2f\n", c.width_px, c.height_px,
                c.fx(), c.fy(), c.cx(), c.cy());
    std::printf("distortion");
    for (double d : c.distortion) {
      std::printf(" %.5f", d);
    }
    std::printf("\nwrote %s\n", a.out.c_str());
  } catch (const tv::VisionError& e) {
    std::cerr << "tp-calibrate: " << e.what() << "\n";
    return 1;
  } catch (const cv::Exception& e) {
    std::cerr << "tp-calibrate: OpenCV: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "tp-calibrate: " << e.what() << "\n";
    return 1;
  }
}
