// OpenCV adapter behind png_stack.h.
#include "png_stack.h"

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

extern "C" int cdsr_eval_png_stack(const char *top, const char *bottom, const char *out) {
    try {
        cv::Mat a = cv::imread(top, cv::IMREAD_COLOR), b = cv::imread(bottom, cv::IMREAD_COLOR);
        if (a.empty() || b.empty()) return -1;
        const int gap = 9, width = std::max(a.cols, b.cols);
        cv::Mat both(a.rows + gap + b.rows, width, CV_8UC3, cv::Scalar(255, 255, 255));
        a.copyTo(both(cv::Rect(0, 0, a.cols, a.rows)));
        cv::line(both, cv::Point(0, a.rows + gap / 2), cv::Point(width - 1, a.rows + gap / 2), cv::Scalar(120, 120, 120), 1);
        b.copyTo(both(cv::Rect(0, a.rows + gap, b.cols, b.rows)));
        return cv::imwrite(out, both) ? 0 : -1;
    } catch (...) {
        return -1;
    }
}
