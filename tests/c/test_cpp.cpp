// The C library from C++17 (tests/test_c.py builds this against the INSTALLED header and library,
// through pkg-config and through CMake): a small RAII wrapper as a C++ program would write one,
// std::vector buffers of interleaved points, std::thread. Same arguments and the same rule as
// test_c.c: every result equals the Rust core's to the bit (NaN: any NaN).
//
//   test_cpp REF GOLDEN...
#include <sds.h>

#include <array>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ref.h"

namespace {

long checks = 0, failures = 0;

void check(bool ok, const std::string &what) {
    checks++;
    if (!ok && ++failures <= 40) fprintf(stderr, "FAIL: %s\n", what.c_str());
}

// A mapping owned by a C++ object; immutable, so shared freely between threads.
// The first value of an array of points (NULL for none: the C API takes n = 0 with NULL).
template <size_t N>
const double *first(const std::vector<std::array<double, N>> &v, size_t k) {
    return v.empty() ? nullptr : &v[0][k];
}
template <size_t N>
double *first(std::vector<std::array<double, N>> &v, size_t k) {
    return v.empty() ? nullptr : &v[0][k];
}

class Mapping {
  public:
    explicit Mapping(const std::string &spec) : h_(nullptr, sds_free) {
        char err[512];
        h_.reset(sds_parse(spec.c_str(), err, sizeof err));
        if (!h_) throw std::invalid_argument(err);
    }
    std::string spec() const {
        std::string s(sds_spec(h_.get(), nullptr, 0), '\0');
        sds_spec(h_.get(), s.data(), s.size() + 1);
        return s;
    }
    // Interleaved (a, b) points to interleaved (x, y) points.
    std::vector<std::array<double, 2>> forward(const std::vector<std::array<double, 2>> &in, unsigned flags = 0) const {
        std::vector<std::array<double, 2>> out(in.size());
        if (sds_forward_f64(h_.get(), in.size(), first(in, 0), 2, first(in, 1), 2, first(out, 0), 2, first(out, 1), 2, flags) != SDS_OK)
            throw std::runtime_error("sds_forward_f64");
        return out;
    }
    std::vector<std::array<double, 2>> inverse(const std::vector<std::array<double, 2>> &in, unsigned flags = 0) const {
        std::vector<std::array<double, 2>> out(in.size());
        if (sds_inverse_f64(h_.get(), in.size(), first(in, 0), 2, first(in, 1), 2, first(out, 0), 2, first(out, 1), 2, flags) != SDS_OK)
            throw std::runtime_error("sds_inverse_f64");
        return out;
    }
    std::array<double, 2> forward(double a, double b) const {
        std::array<double, 2> r;
        sds_forward(h_.get(), a, b, &r[0], &r[1]);
        return r;
    }
    std::array<double, 2> inverse(double a, double b) const {
        std::array<double, 2> r;
        sds_inverse(h_.get(), a, b, &r[0], &r[1]);
        return r;
    }
    std::vector<std::array<double, SDS_TISSOT_COUNT>> tissot(const std::vector<std::array<double, 2>> &in) const {
        std::vector<std::array<double, SDS_TISSOT_COUNT>> out(in.size());
        sds_tissot_f64(h_.get(), in.size(), first(in, 0), 2, first(in, 1), 2, first(out, 0), SDS_TISSOT_COUNT, 0);
        return out;
    }

  private:
    std::unique_ptr<sds_mapping, decltype(&sds_free)> h_;
};

std::vector<std::string> catalogue() {
    std::vector<std::string> v;
    for (size_t i = 0; i < sds_mapping_count(); i++) v.emplace_back(sds_mapping_name(i));
    return v;
}

// Golden f64 blocks: one point and interleaved arrays against the core; the f32 blocks are
// test_c.c's.
long golden_mismatches(const golden_set &gs, const ref_file &r, unsigned flags) {
    long bad = 0;
    for (size_t k = 0; k < gs.n; k++) {
        const golden_block &b = gs.b[k];
        const ref_section *g = ref_nth(&r, 'G', k);
        if (b.f32 || b.n == 0) continue;
        Mapping m(b.spec);
        std::vector<std::array<double, 2>> in(b.n);
        for (size_t i = 0; i < b.n; i++) in[i] = {b.a[i], b.b[i]};
        auto out = b.forward ? m.forward(in, flags) : m.inverse(in, flags);
        for (size_t i = 0; i < b.n; i++) {
            auto one = b.forward ? m.forward(in[i][0], in[i][1]) : m.inverse(in[i][0], in[i][1]);
            const uint64_t *row = g->v + i * 4;
            bad += !same64(one[0], row[0]) || !same64(one[1], row[1]) || !same64(out[i][0], row[2]) || !same64(out[i][1], row[3]);
            bad += !golden_ok(&b, i, out[i][0], out[i][1]);
        }
    }
    return bad;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: test_cpp REF GOLDEN...\n");
        return 2;
    }
    ref_file r = ref_read(argv[1]);
    golden_set gs = golden_read(argc - 2, argv + 2);

    auto names = catalogue();
    check(names.size() == ref_count(&r, 'L'), "catalogue size");
    for (size_t i = 0; i < names.size() && i < ref_count(&r, 'L'); i++) {
        check(names[i] == ref_nth(&r, 'L', i)->field[0], "catalogue name " + names[i]);
        check(Mapping(names[i]).spec() == names[i], "canonical spec of " + names[i]);
    }
    for (size_t i = 0; i < ref_count(&r, 'E'); i++) {
        const ref_section *s = ref_nth(&r, 'E', i);
        try {
            Mapping m(s->field[0]);
            check(false, std::string("bad spec parsed: ") + s->field[0]);
        } catch (const std::invalid_argument &e) {
            check(std::string(e.what()) == s->field[1], std::string("message: ") + e.what());
        }
    }
    check(ref_count(&r, 'G') == gs.n, "golden blocks");
    long bad = golden_mismatches(gs, r, 0);
    check(bad == 0, "golden f64 blocks: " + std::to_string(bad) + " points differ from the core or the golden values");

    // Tissot rows as std::array, against the core's one-point values
    for (size_t k = 0; k < ref_count(&r, 'T'); k++) {
        const ref_section *s = ref_nth(&r, 'T', k);
        Mapping m(s->field[0]);
        std::vector<std::array<double, 2>> in(s->n);
        for (size_t i = 0; i < s->n; i++) in[i] = {ref_f64(s->v[i * 11]), ref_f64(s->v[i * 11 + 1])};
        auto rows = m.tissot(in);
        long wrong = 0;
        for (size_t i = 0; i < s->n; i++)
            for (int j = 0; j < SDS_TISSOT_COUNT; j++) wrong += !same64(rows[i][j], s->v[i * 11 + 2 + j]);
        check(wrong == 0, std::string("Tissot rows of ") + s->field[0]);
    }

    // Threads: the golden run again from several threads at once, on one set of handles each
    // and on one shared handle with large arrays, with and without SDS_SERIAL.
    std::atomic<long> thread_bad{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; t++)
        pool.emplace_back([&, t] { thread_bad += golden_mismatches(gs, r, t % 2 ? SDS_SERIAL : 0); });
    const Mapping shared("sphere/lambert/elliptical,lat0=30,lon0=10");
    const size_t n = 100000;
    std::vector<std::array<double, 2>> pts(n);
    for (size_t i = 0; i < n; i++) pts[i] = {-3.1 + 6.2 * double(i) / n, -1.5 + 3.0 * double((i * 7919) % n) / n};
    const auto want = shared.forward(pts, SDS_SERIAL);
    for (int t = 0; t < 4; t++)
        pool.emplace_back([&, t] {
            auto got = shared.forward(pts, t % 2 ? SDS_SERIAL : 0);
            for (size_t i = 0; i < n; i++) thread_bad += ref_bits(got[i][0]) != ref_bits(want[i][0]) || ref_bits(got[i][1]) != ref_bits(want[i][1]);
        });
    for (auto &th : pool) th.join();
    check(thread_bad == 0, "threads: " + std::to_string(thread_bad.load()) + " results differ");

    printf("sds C API (C++17, sds %s): %zu golden blocks\n", sds_version(), gs.n);
    printf("%ld passed, %ld failed\n", checks - failures, failures);
    return failures ? 1 : 0;
}
