#include "niw/dtw/bank.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include "kernel.hpp"

namespace niw::dtw {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kNone = static_cast<std::size_t>(-1);
}  // namespace

const char* to_string(Kernel k)
{
    switch (k) {
    case Kernel::automatic: return "automatic";
    case Kernel::scalar: return "scalar";
    case Kernel::sse2: return "sse2";
    case Kernel::avx2: return "avx2";
    }
    return "?";
}

bool avx2_available() { return kernel::avx2_kernels() != nullptr; }

struct TemplateBank::Impl {
    struct Lane {
        std::size_t block = 0, lane = 0, m = 0, row0 = 0, window = 0;
        double threshold = 0;
        int64_t min_length = 1, delay = 64;
        bool pending = false;
        float dmin = 0;
        int64_t ts = 0, te = 0;
    };
    struct Block {
        std::size_t rows = 0;
        std::vector<float> y, mask, d;
        std::vector<float> xr;               // [C][k][B] the last C columns' inputs
        std::vector<int64_t> xt;             // [C] their sample indices
        std::size_t slot = 0, stored = 0;
        std::vector<int32_t> s, lo, hi;
        std::vector<std::size_t> tmpl;       // template per lane (kNone: empty)
        std::vector<std::size_t> xsrc;       // lane's offset into the normalised frame(s)
        kernel::ColumnFn fn = nullptr;
    };

    Kernel which = Kernel::scalar;
    std::size_t lanes = 1, k = 1;
    std::vector<Block> blocks;
    std::vector<Lane> tl;                   // per template
    std::vector<ZNormaliser> z;
    std::vector<float> frame, zx;
    std::vector<Match> out;
    std::size_t cells = 0;

    void reset()
    {
        for (auto& b : blocks) {
            std::fill(b.d.begin(), b.d.end(), kInf);
            b.slot = b.stored = 0;
        }
        for (auto& l : tl) l.pending = false;
        for (auto& n : z) n.reset();
    }

    // Drops every path of template l that started at or before its match's end, exactly:
    // its lane is recomputed from te + 1 over the buffered columns, with the kernels'
    // operations in their order (so the lane holds what the kernel would have made).
    void restart(const Lane& l)
    {
        Block& b = blocks[l.block];
        const std::size_t B = lanes, j = l.lane, C = b.xt.size();
        for (std::size_t i = l.row0; i < b.rows; ++i) b.d[i * B + j] = kInf;
        const float* ys = b.y.data();
        for (std::size_t back = b.stored; back > 0; --back) {
            const std::size_t at = (b.slot + C - back) % C;
            const int64_t tau = b.xt[at];
            if (tau <= l.te) continue;
            const float* x = b.xr.data() + at * k * B;
            const auto t32 = static_cast<uint32_t>(tau);
            float h = 0, diag = 0;
            int32_t sh = static_cast<int32_t>(t32), sdiag = sh;
            for (std::size_t i = l.row0; i < b.rows; ++i) {
                const std::size_t cell = i * B + j;
                const float up = b.d[cell];
                const int32_t sup = b.s[cell];
                const float m2 = up < diag ? up : diag;
                const int32_t s2 = up < diag ? sup : sdiag;
                const float best = h <= m2 ? h : m2;
                const int32_t st = h <= m2 ? sh : s2;
                float cost = std::fabs(x[j] - ys[(i * k) * B + j]);
                for (std::size_t c = 1; c < k; ++c) cost += std::fabs(x[c * B + j] - ys[(i * k + c) * B + j]);
                float dn = best + cost;
                const auto age = static_cast<int32_t>(t32 - static_cast<uint32_t>(st));
                if (age < b.lo[cell] || age > b.hi[cell]) dn = kInf;
                b.d[cell] = dn;
                b.s[cell] = st;
                diag = up;
                sdiag = sup;
                h = dn;
                sh = st;
            }
        }
    }
};

TemplateBank::TemplateBank(const StreamSettings& settings, Kernel kernel)
{
    rebuild({}, settings, kernel);
}

TemplateBank::~TemplateBank() = default;
TemplateBank::TemplateBank(TemplateBank&&) noexcept = default;
TemplateBank& TemplateBank::operator=(TemplateBank&&) noexcept = default;

Kernel TemplateBank::kernel() const { return impl_->which; }
std::size_t TemplateBank::cells_per_sample() const { return impl_->cells; }

void TemplateBank::rebuild(std::vector<Template> templates, const StreamSettings& settings, Kernel kernel)
{
    validate(settings);
    for (std::size_t i = 0; i < templates.size(); ++i) {
        validate(templates[i]);
        if (templates[i].channels != settings.channels)
            throw std::invalid_argument("template " + std::to_string(i) + " has " +
                                        std::to_string(templates[i].channels) + " channels, the stream " +
                                        std::to_string(settings.channels));
    }
    if (kernel == Kernel::avx2 && !avx2_available())
        throw std::invalid_argument("this CPU has no AVX2");

    auto impl = std::make_unique<Impl>();
    const std::size_t n = templates.size();
    Kernel which = kernel;
    if (which == Kernel::automatic) {
        if (n >= 6) which = avx2_available() ? Kernel::avx2 : Kernel::sse2;
        else if (n >= 3) which = Kernel::sse2;
        else which = Kernel::scalar;
    }
    const kernel::Kernels& ks = which == Kernel::avx2 ? *kernel::avx2_kernels()
                                : which == Kernel::sse2 ? kernel::sse2_kernels()
                                                        : kernel::scalar_kernels();
    impl->which = which;
    impl->lanes = ks.lanes;
    impl->k = settings.channels;
    const std::size_t B = ks.lanes, k = settings.channels;

    // z-normalisation: one streaming normaliser per distinct window.
    std::map<std::size_t, std::size_t> windows;
    impl->tl.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t w = settings.z_window ? settings.z_window : templates[i].length();
        if (settings.normalisation == Normalisation::z_score) {
            auto [it, fresh] = windows.emplace(w, windows.size());
            if (fresh) impl->z.emplace_back(k, w, settings.flat_std);
            impl->tl[i].window = it->second;
        }
    }
    impl->frame.assign(k, 0.0f);
    impl->zx.assign(std::max<std::size_t>(impl->z.size(), 1) * k, 0.0f);

    // Blocks: templates by decreasing length, B at a time.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return templates[a].length() > templates[b].length(); });
    std::vector<int64_t> lo, hi;
    for (std::size_t first = 0; first < n; first += B) {
        Impl::Block b;
        const std::size_t used = std::min(B, n - first);
        const std::size_t M = templates[order[first]].length();
        b.rows = M;
        b.tmpl.assign(B, kNone);
        b.xsrc.assign(B, 0);
        b.y.assign(M * k * B, 0.0f);
        b.mask.assign(M * B, std::bit_cast<float>(0x7fffffffu));
        b.lo.assign(M * B, std::numeric_limits<int32_t>::min());
        b.hi.assign(M * B, std::numeric_limits<int32_t>::max());
        b.d.assign(M * B, kInf);
        b.s.assign(M * B, 0);
        const std::size_t C = report_delay(M);
        b.xr.assign(C * k * B, 0.0f);
        b.xt.assign(C, 0);
        bool masked = false, limited = false;
        for (std::size_t j = 0; j < used; ++j) {
            const std::size_t ti = order[first + j];
            Template t = templates[ti];
            if (settings.normalisation == Normalisation::z_score) z_normalise(t.values, k, settings.flat_std);
            const std::size_t m = t.length(), row0 = M - m;
            masked |= m != M;
            b.tmpl[j] = ti;
            b.xsrc[j] = settings.normalisation == Normalisation::z_score ? impl->tl[ti].window * k : 0;
            for (std::size_t i = 0; i < row0; ++i) b.mask[i * B + j] = 0.0f;
            for (std::size_t i = 0; i < m; ++i)
                for (std::size_t c = 0; c < k; ++c) b.y[((row0 + i) * k + c) * B + j] = t.at(i, c);
            if (constrained(t.options)) {
                limited = true;
                age_bounds(t.options, m, lo, hi);
                for (std::size_t i = 0; i < m; ++i) {
                    b.lo[(row0 + i) * B + j] = static_cast<int32_t>(lo[i]);
                    b.hi[(row0 + i) * B + j] = static_cast<int32_t>(hi[i]);
                }
            }
            auto& l = impl->tl[ti];
            l.block = impl->blocks.size();
            l.lane = j;
            l.m = m;
            l.row0 = row0;
            l.threshold = t.options.threshold;
            l.min_length = static_cast<int64_t>(t.options.min_length);
            l.delay = static_cast<int64_t>(report_delay(m));
            impl->cells += m;
        }
        b.fn = ks.fn[masked][limited][k == 1];
        impl->blocks.push_back(std::move(b));
    }
    impl->out.reserve(n);

    templates_ = std::move(templates);
    settings_ = settings;
    requested_ = kernel;
    impl_ = std::move(impl);
}

std::size_t TemplateBank::add(const Template& t)
{
    auto next = templates_;
    next.push_back(t);
    rebuild(std::move(next), settings_, requested_);
    return templates_.size() - 1;
}

void TemplateBank::set_templates(std::span<const Template> templates)
{
    rebuild(std::vector<Template>(templates.begin(), templates.end()), settings_, requested_);
}

void TemplateBank::remove(std::size_t index)
{
    if (index >= templates_.size())
        throw std::invalid_argument("no template " + std::to_string(index) + " (the bank has " +
                                    std::to_string(templates_.size()) + ")");
    auto next = templates_;
    next.erase(next.begin() + static_cast<std::ptrdiff_t>(index));
    rebuild(std::move(next), settings_, requested_);
}

void TemplateBank::clear() { rebuild({}, settings_, requested_); }

void TemplateBank::set_options(std::size_t index, const MatchOptions& options)
{
    if (index >= templates_.size())
        throw std::invalid_argument("no template " + std::to_string(index) + " (the bank has " +
                                    std::to_string(templates_.size()) + ")");
    auto next = templates_;
    next[index].options = options;
    rebuild(std::move(next), settings_, requested_);
}

void TemplateBank::set_threshold(std::size_t index, double threshold)
{
    if (index >= templates_.size())
        throw std::invalid_argument("no template " + std::to_string(index));
    MatchOptions o = templates_[index].options;
    o.threshold = threshold;
    set_options(index, o);
}

void TemplateBank::set_settings(const StreamSettings& settings) { rebuild(templates_, settings, requested_); }
void TemplateBank::set_kernel(Kernel kernel) { rebuild(templates_, settings_, kernel); }

void TemplateBank::set_standing_weight(double weight)
{
    if (!(weight > 0) || !std::isfinite(weight))
        throw std::invalid_argument("the standing weight must be a finite number > 0");
    settings_.standing_weight = weight;
}

void TemplateBank::reset()
{
    impl_->reset();
    t_ = 0;
    skipped_ = 0;
}

std::span<const Match> TemplateBank::flush()
{
    Impl& im = *impl_;
    im.out.clear();
    for (std::size_t ti = 0; ti < im.tl.size(); ++ti) {
        auto& l = im.tl[ti];
        if (!l.pending) continue;
        l.pending = false;
        im.restart(l);
        im.out.push_back(Match{ti, l.ts, l.te, l.dmin});
    }
    return im.out;
}

std::span<const Match> TemplateBank::push(std::span<const float> frame)
{
    Impl& im = *impl_;
    const std::size_t k = im.k, B = im.lanes;
    if (frame.size() != k)
        throw std::invalid_argument("frame has " + std::to_string(frame.size()) + " values, expected " +
                                    std::to_string(k));
    im.out.clear();
    const int64_t t = t_++;
    for (float v : frame)
        if (!std::isfinite(v)) {
            ++skipped_;
            return {};
        }
    for (std::size_t c = 0; c < k; ++c) {
        float v = frame[c];
        if (settings_.normalisation == Normalisation::body_weight && (settings_.weight_channels >> c & 1u))
            v = static_cast<float>(v / settings_.standing_weight);
        im.frame[c] = v;
    }
    const float* src = im.frame.data();
    if (!im.z.empty()) {
        for (std::size_t w = 0; w < im.z.size(); ++w) im.z[w].push(im.frame.data(), im.zx.data() + w * k);
        src = im.zx.data();
    }
    const auto t32 = static_cast<int32_t>(static_cast<uint32_t>(t));
    for (auto& b : im.blocks) {
        float* x = b.xr.data() + b.slot * k * B;
        for (std::size_t j = 0; j < B; ++j)
            for (std::size_t c = 0; c < k; ++c) x[c * B + j] = src[b.xsrc[j] + c];
        b.xt[b.slot] = t;
        b.slot = (b.slot + 1) % b.xt.size();
        b.stored = std::min(b.stored + 1, b.xt.size());
        const kernel::Column col{x, b.y.data(), b.mask.data(), b.lo.data(), b.hi.data(),
                                 b.d.data(), b.s.data(), b.rows, k, t32};
        b.fn(col);
    }

    const auto tu = static_cast<uint32_t>(t);
    for (std::size_t ti = 0; ti < im.tl.size(); ++ti) {
        auto& l = im.tl[ti];
        Impl::Block& b = im.blocks[l.block];
        if (l.pending) {
            bool live = false;
            const int64_t oldest = t - l.te;   // a path with age >= this started at or before te
            for (std::size_t i = l.row0; i < b.rows && !live; ++i) {
                const std::size_t at = i * B + l.lane;
                const auto age = static_cast<int32_t>(tu - static_cast<uint32_t>(b.s[at]));
                live = b.d[at] < l.dmin && age >= oldest;
            }
            if (!live || t - l.te + 1 >= l.delay) {
                l.pending = false;
                im.restart(l);
                im.out.push_back(Match{ti, l.ts, l.te, l.dmin});
            }
        }
        const std::size_t at = (b.rows - 1) * B + l.lane;
        const float dm = b.d[at];
        const auto age = static_cast<int32_t>(tu - static_cast<uint32_t>(b.s[at]));
        if (dm <= l.threshold && age + 1 >= l.min_length && (!l.pending || dm < l.dmin)) {
            l.pending = true;
            l.dmin = dm;
            l.ts = t - age;
            l.te = t;
        }
    }
    return im.out;
}

}  // namespace niw::dtw
