// Box2D adapter; see b2.h. The world holds static fixtures only (plus the
// kinematic robot), so nothing is ever stepped: queries go straight to
// Box2D's broad-phase tree and shape ray casts.
#include "b2.h"

#include <box2d/box2d.h>

#include <cmath>
#include <new>

struct cdsr_b2 {
    b2World world{b2Vec2(0.0f, 0.0f)};
    b2Body *statics = nullptr;
    b2Body *robot = nullptr;
    int nsegments = 0;
};

// Tags are stored offset by 16 so that 0 (Box2D's "no user data") is never one.
static uintptr_t tag_to_ud(int tag) { return (uintptr_t)(intptr_t)(tag + 16); }
static int ud_to_tag(b2Fixture *f) { return (int)(intptr_t)f->GetUserData().pointer - 16; }

extern "C" cdsr_b2_t *cdsr_b2_create(void)
{
    cdsr_b2_t *b = new (std::nothrow) cdsr_b2_t;
    if (!b)
        return nullptr;
    b2BodyDef def;
    def.type = b2_staticBody;
    b->statics = b->world.CreateBody(&def);
    return b;
}

extern "C" void cdsr_b2_free(cdsr_b2_t *b) { delete b; }

extern "C" bool cdsr_b2_add_segment(cdsr_b2_t *b, double ax, double ay, double bx, double by, int tag)
{
    if (std::hypot(bx - ax, by - ay) < b2_linearSlop)
        return false;
    b2EdgeShape edge;
    edge.SetTwoSided(b2Vec2((float)ax, (float)ay), b2Vec2((float)bx, (float)by));
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.userData.pointer = tag_to_ud(tag);
    b->statics->CreateFixture(&fd);
    b->nsegments++;
    return true;
}

extern "C" int cdsr_b2_segment_count(const cdsr_b2_t *b) { return b->nsegments; }

extern "C" bool cdsr_b2_add_robot(cdsr_b2_t *b, double radius)
{
    if (b->robot)
        return false;
    b2BodyDef def;
    def.type = b2_kinematicBody;
    b->robot = b->world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = (float)radius;
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.userData.pointer = tag_to_ud(CDSR_B2_TAG_ROBOT);
    b->robot->CreateFixture(&fd);
    return true;
}

extern "C" void cdsr_b2_set_robot(cdsr_b2_t *b, double x, double y, double theta)
{
    if (b->robot)
        b->robot->SetTransform(b2Vec2((float)x, (float)y), (float)theta);
}

namespace {

// Closest hit, skipping the robot and one chosen tag: returning -1 filters
// a fixture, returning the fraction clips the ray so later hits are nearer.
struct ClosestFiltered : b2RayCastCallback {
    int ignore;
    bool hit = false;
    float fraction = 1.0f;
    int tag = CDSR_B2_TAG_NONE;
    explicit ClosestFiltered(int ig) : ignore(ig) {}
    float ReportFixture(b2Fixture *f, const b2Vec2 &, const b2Vec2 &, float frac) override
    {
        int t = ud_to_tag(f);
        if (t == CDSR_B2_TAG_ROBOT || t == ignore)
            return -1.0f;
        hit = true;
        fraction = frac;
        tag = t;
        return frac;
    }
};

// The bare closest-hit callback of the benchmark's reference loop.
struct Closest : b2RayCastCallback {
    float fraction = 1.0f;
    float ReportFixture(b2Fixture *, const b2Vec2 &, const b2Vec2 &, float frac) override
    {
        fraction = frac;
        return frac;
    }
};

struct Overlap : b2QueryCallback {
    b2CircleShape circle;
    b2Transform xf;
    bool found = false;
    bool ReportFixture(b2Fixture *f) override
    {
        if (ud_to_tag(f) == CDSR_B2_TAG_ROBOT)
            return true;
        const b2Shape *s = f->GetShape();
        for (int c = 0; c < s->GetChildCount(); c++)
            if (b2TestOverlap(&circle, 0, s, c, xf, f->GetBody()->GetTransform())) {
                found = true;
                return false;
            }
        return true;
    }
};

} // namespace

extern "C" bool cdsr_b2_raycast(const cdsr_b2_t *b, double x1, double y1, double x2, double y2,
                                int ignore_tag, double *fraction, int *tag)
{
    ClosestFiltered cb(ignore_tag);
    b2Vec2 p1((float)x1, (float)y1), p2((float)x2, (float)y2);
    if ((p2 - p1).LengthSquared() > 0.0f)
        b->world.RayCast(&cb, p1, p2);
    if (fraction)
        *fraction = cb.hit ? cb.fraction : 1.0;
    if (tag)
        *tag = cb.tag;
    return cb.hit;
}

extern "C" void cdsr_b2_fan(const cdsr_b2_t *b, double x, double y, const double *dirs, int n,
                            double range, float *out)
{
    b2Vec2 p1((float)x, (float)y);
    for (int i = 0; i < n; i++) {
        // Filtered, because a scan may be asked for at a pose the robot body
        // is not at (tests, the benchmark), and then its circle is in the way.
        ClosestFiltered cb(CDSR_B2_TAG_NONE);
        b2Vec2 p2((float)(x + range * dirs[2 * i]), (float)(y + range * dirs[2 * i + 1]));
        b->world.RayCast(&cb, p1, p2);
        out[i] = (float)(cb.fraction * range);
    }
}

extern "C" bool cdsr_b2_circle_overlaps(const cdsr_b2_t *b, double x, double y, double r)
{
    Overlap cb;
    cb.circle.m_radius = (float)r;
    cb.xf.Set(b2Vec2((float)x, (float)y), 0.0f);
    b2AABB box;
    box.lowerBound = b2Vec2((float)(x - r), (float)(y - r));
    box.upperBound = b2Vec2((float)(x + r), (float)(y + r));
    b->world.QueryAABB(&cb, box);
    return cb.found;
}

extern "C" void cdsr_b2_bench_raw_rays(const cdsr_b2_t *b, const float *rays, int n, float *out)
{
    for (int i = 0; i < n; i++) {
        Closest cb;
        b->world.RayCast(&cb, b2Vec2(rays[4 * i], rays[4 * i + 1]), b2Vec2(rays[4 * i + 2], rays[4 * i + 3]));
        out[i] = cb.fraction;
    }
}
