// OpenCV behind canvas.h: everything else in the renderer is C.
#include "canvas.h"

#include <new>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

struct cdsr_canvas {
    cv::Mat img;
};

namespace {

constexpr int kShift = 4; // sub-pixel bits for OpenCV's drawing functions
constexpr double kScale = 1 << kShift;

cv::Scalar bgr(cdsr_rgb_t c) { return cv::Scalar(c.b, c.g, c.r); }
cv::Point fixed(double x, double y) { return cv::Point(cvRound(x * kScale), cvRound(y * kScale)); }

std::vector<cv::Point> points(const double *xy, int n)
{
    std::vector<cv::Point> p;
    p.reserve(n > 0 ? n : 0);
    for (int i = 0; i < n; i++)
        p.push_back(fixed(xy[2 * i], xy[2 * i + 1]));
    return p;
}

// A C caller cannot catch: every OpenCV call below runs inside this, and a
// throw (a negative radius, out of memory) becomes -1 with nothing drawn
// past the throw.
template <typename F> int guarded(F draw)
{
    try {
        draw();
        return 0;
    } catch (...) {
        return -1;
    }
}

int font(int bold) { return bold ? cv::FONT_HERSHEY_DUPLEX : cv::FONT_HERSHEY_SIMPLEX; }
double font_scale(double size) { return size * 0.75; }
int font_thickness(int bold, double size) { return bold || size >= 1.0 ? 2 : 1; }

} // namespace

extern "C" {

cdsr_canvas_t *cdsr_canvas_new(int width, int height, cdsr_rgb_t background)
{
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        return nullptr;
    try {
        cdsr_canvas_t *c = new cdsr_canvas_t;
        c->img = cv::Mat(height, width, CV_8UC3, bgr(background));
        return c;
    } catch (...) {
        return nullptr;
    }
}

void cdsr_canvas_free(cdsr_canvas_t *c) { delete c; }

int cdsr_canvas_line(cdsr_canvas_t *c, double x0, double y0, double x1, double y1, cdsr_rgb_t colour, int thickness)
{
    return guarded([&] { cv::line(c->img, fixed(x0, y0), fixed(x1, y1), bgr(colour), thickness, cv::LINE_AA, kShift); });
}

int cdsr_canvas_polyline(cdsr_canvas_t *c, const double *xy, int n, int closed, cdsr_rgb_t colour, int thickness)
{
    if (n < 2)
        return 0;
    return guarded([&] {
        std::vector<std::vector<cv::Point>> pts{points(xy, n)};
        cv::polylines(c->img, pts, closed != 0, bgr(colour), thickness, cv::LINE_AA, kShift);
    });
}

static void blend_fill(cdsr_canvas_t *c, const double *xy, int n, cdsr_rgb_t colour, double alpha)
{
    std::vector<std::vector<cv::Point>> pts{points(xy, n)};
    // Blend only inside the polygon's bounding box: the rest is untouched.
    cv::Rect box = cv::boundingRect(pts[0]);
    box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2, (box.height >> kShift) + 2) &
          cv::Rect(0, 0, c->img.cols, c->img.rows);
    if (box.area() <= 0)
        return;
    cv::Mat mask = cv::Mat::zeros(c->img.size(), CV_8UC1);
    cv::fillPoly(mask, pts, cv::Scalar(255), cv::LINE_AA, kShift);
    cv::Mat roi = c->img(box), m = mask(box);
    for (int y = 0; y < roi.rows; y++) {
        cv::Vec3b *row = roi.ptr<cv::Vec3b>(y);
        const unsigned char *mr = m.ptr<unsigned char>(y);
        for (int x = 0; x < roi.cols; x++) {
            if (!mr[x])
                continue;
            double a = alpha * mr[x] / 255.0;
            const unsigned char want[3] = {colour.b, colour.g, colour.r};
            for (int k = 0; k < 3; k++)
                row[x][k] = cv::saturate_cast<unsigned char>(row[x][k] * (1.0 - a) + want[k] * a);
        }
    }
}

int cdsr_canvas_fill(cdsr_canvas_t *c, const double *xy, int n, cdsr_rgb_t colour, double alpha)
{
    if (n < 3)
        return 0;
    return guarded([&] { blend_fill(c, xy, n, colour, alpha); });
}

int cdsr_canvas_rect(cdsr_canvas_t *c, double x0, double y0, double x1, double y1, cdsr_rgb_t colour, int filled)
{
    return guarded([&] {
        cv::rectangle(c->img, fixed(x0, y0), fixed(x1, y1), bgr(colour), filled ? cv::FILLED : 1, cv::LINE_AA,
                      kShift);
    });
}

int cdsr_canvas_circle(cdsr_canvas_t *c, double x, double y, double radius, cdsr_rgb_t colour, int filled)
{
    return guarded([&] {
        cv::circle(c->img, fixed(x, y), cvRound(radius * kScale), bgr(colour), filled ? cv::FILLED : 1, cv::LINE_AA,
                   kShift);
    });
}

int cdsr_canvas_text(cdsr_canvas_t *c, double x, double y, const char *text, double size, cdsr_rgb_t colour, int bold)
{
    return guarded([&] {
        cv::putText(c->img, text, cv::Point(cvRound(x), cvRound(y)), font(bold), font_scale(size), bgr(colour),
                    font_thickness(bold, size), cv::LINE_AA);
    });
}

int cdsr_canvas_text_size(const char *text, double size, int bold, int *width, int *height)
{
    *width = *height = 0;
    return guarded([&] {
        int base = 0;
        cv::Size s = cv::getTextSize(text, font(bold), font_scale(size), font_thickness(bold, size), &base);
        *width = s.width;
        *height = s.height;
    });
}

int cdsr_canvas_save_png(const cdsr_canvas_t *c, const char *path)
{
    try {
        return cv::imwrite(path, c->img) ? 0 : -1;
    } catch (...) {
        return -1;
    }
}

cdsr_canvas_t *cdsr_canvas_load(const char *path)
{
    try {
        cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
        if (img.empty())
            return nullptr;
        cdsr_canvas_t *c = new cdsr_canvas_t;
        c->img = img;
        return c;
    } catch (...) {
        return nullptr;
    }
}

int cdsr_canvas_width(const cdsr_canvas_t *c) { return c->img.cols; }
int cdsr_canvas_height(const cdsr_canvas_t *c) { return c->img.rows; }

cdsr_rgb_t cdsr_canvas_get(const cdsr_canvas_t *c, int x, int y)
{
    if (x < 0 || y < 0 || x >= c->img.cols || y >= c->img.rows)
        return cdsr_rgb_t{0, 0, 0};
    cv::Vec3b p = c->img.at<cv::Vec3b>(y, x);
    return cdsr_rgb_t{p[2], p[1], p[0]};
}

} // extern "C"
