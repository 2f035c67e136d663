// scans2rawlog: our text scans format (../shared/datasets/README.md) to an
// MRPT rawlog (action/sensory-frame pairs), so that MRPT's icp-slam runs on
// exactly the logs cdsr-slam-replay reads. A comparison tool only: built by
// tools/mrpt/icp-slam-compare.sh against Debian's libmrpt-dev, never part of
// the cdsr build.
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
    if (argc != 3 || std::string(argv[1]) == "--help") {
        std::fprintf(argc == 2 ? stdout : stderr,
                     "usage: scans2rawlog IN.scans.txt OUT.rawlog\n"
                     "Writes one odometry action and one 2D range scan per line of IN.\n"
                     "Exit: 0 ok, 1 error, 2 usage.\n");
        return argc == 2 ? 0 : 2;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::fprintf(stderr, "scans2rawlog: cannot read %s\n", argv[1]);
        return 1;
    }
    mrpt::io::CFileGZOutputStream out;
    if (!out.open(argv[2])) {
        std::fprintf(stderr, "scans2rawlog: cannot write %s\n", argv[2]);
        return 1;
    }
    auto arch = mrpt::serialization::archiveFrom(out);
    double sx = 0, sy = 0, sz = 0;
    std::string line;
    mrpt::poses::CPose2D prev;
    bool first = true;
    long lineno = 0, nscans = 0;
    while (std::getline(in, line)) {
        lineno++;
        if (line.rfind("#SENSOR_POSE", 0) == 0) {
            std::istringstream h(line.substr(12));
            h >> sx >> sy >> sz;
            continue;
        }
        if (line.empty() || line[0] == '#') continue;
        std::istringstream s(line);
        long long utime;
        double ox, oy, oth, amin, astep, rmax;
        int n;
        if (!(s >> utime >> ox >> oy >> oth >> n >> amin >> astep >> rmax) || n < 2) {
            std::fprintf(stderr, "scans2rawlog: %s:%ld: bad scan line\n", argv[1], lineno);
            return 1;
        }
        std::vector<float> r(n);
        std::vector<char> valid(n);
        for (int i = 0; i < n; i++) {
            if (!(s >> r[i])) {
                std::fprintf(stderr, "scans2rawlog: %s:%ld: %d ranges declared\n", argv[1], lineno, n);
                return 1;
            }
            valid[i] = r[i] > 0 && r[i] < rmax;
        }
        mrpt::poses::CPose2D odo(ox, oy, oth);
        mrpt::obs::CActionCollection acts;
        mrpt::obs::CActionRobotMovement2D mov;
        mrpt::obs::CActionRobotMovement2D::TMotionModelOptions opts;
        mov.computeFromOdometry(first ? mrpt::poses::CPose2D() : odo - prev, opts);
        mov.timestamp = mrpt::Clock::fromDouble(utime * 1e-6);
        acts.insert(mov);
        prev = odo;
        first = false;

        auto scan = mrpt::obs::CObservation2DRangeScan::Create();
        scan->sensorLabel = "LASER";
        scan->timestamp = mrpt::Clock::fromDouble(utime * 1e-6);
        scan->aperture = static_cast<float>(std::fabs(astep) * (n - 1));
        scan->rightToLeft = astep > 0;
        scan->maxRange = static_cast<float>(rmax);
        // Our bearings are in the robot frame: the middle beam's bearing is
        // the sensor's yaw.
        double yaw = amin + 0.5 * astep * (n - 1);
        scan->sensorPose = mrpt::poses::CPose3D(sx, sy, sz, yaw, 0, 0);
        scan->resizeScan(n);
        for (int i = 0; i < n; i++) {
            // rightToLeft false: MRPT's beam 0 is the leftmost one.
            int k = astep > 0 ? i : n - 1 - i;
            scan->setScanRange(i, valid[k] ? r[k] : 0.0f);
            scan->setScanRangeValidity(i, valid[k] != 0);
        }
        mrpt::obs::CSensoryFrame sf;
        sf.insert(scan);
        arch << acts << sf;
        nscans++;
    }
    std::fprintf(stderr, "scans2rawlog: %ld scans\n", nscans);
    return 0;
}
