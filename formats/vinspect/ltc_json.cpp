// vinspect for ltc.bin.
#include <algorithm>
#include <sstream>

#include "json_parts.h"

namespace verve::inspect {

using namespace ltc;

Json ltc_json(const Tables& t, const Options& options) {
    Json j = format_head("ltc", ltc::kVersion.major, ltc::kVersion.minor);
    j["size"] = t.size;
    j["encoding"] = encoding_name(t.encoding);
    j["axes"] = {{"x", roughness_axis_name(t.roughness_axis)}, {"y", theta_axis_name(t.theta_axis)}};
    j["index"] = "a + N * t";
    j["channels"] = {{"ltc1", ltc1_channel_names(t.ltc1_layout)}, {"ltc2", ltc2_channel_names(t.ltc2_layout)}};
    j["min_alpha"] = t.min_alpha;
    j["max_theta_deg"] = t.max_theta_deg;
    if (t.stats.empty()) {
        j["stats"] = nullptr;
    } else {
        std::vector<float> node, mid;
        for (const CellStats& c : t.stats) {
            node.push_back(c.lobe_error_node);
            mid.push_back(c.lobe_error_mid);
        }
        auto median = [](std::vector<float> v) {
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        j["stats"] = {{"median_lobe_error_node", median(node)},
                      {"max_lobe_error_node", *std::max_element(node.begin(), node.end())},
                      {"median_lobe_error_mid", median(mid)},
                      {"max_lobe_error_mid", *std::max_element(mid.begin(), mid.end())}};
    }
    if (options.data) {
        j["ltc1"] = t.ltc1;
        j["ltc2"] = t.ltc2;
        if (!t.stats.empty()) {
            Json cells = Json::array();
            for (const CellStats& c : t.stats)
                cells.push_back({c.lobe_error_node, c.lobe_error_mid, c.magnitude_error, c.horizon_energy});
            j["cell_stats"] = cells;
        }
    }
    return j;
}

std::string ltc_summary(const Tables& t) {
    std::ostringstream out;
    out << "ltc " << ltc::kVersion.major << "." << ltc::kVersion.minor << ": " << t.size << "x" << t.size << " "
        << encoding_name(t.encoding) << ", x = " << roughness_axis_name(t.roughness_axis)
        << ", y = " << theta_axis_name(t.theta_axis) << ", min alpha " << t.min_alpha << ", max theta "
        << t.max_theta_deg << " deg" << (t.stats.empty() ? "" : ", with fit statistics") << "\n";
    return out.str();
}

}  // namespace verve::inspect
