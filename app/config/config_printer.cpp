// The parameter table as text: aligned columns for `--print-config`, or a Markdown table for docs/app.md.
#include <algorithm>
#include <iomanip>
#include <sstream>

#include "app/config/config.hpp"
#include "app/config/config_detail.hpp"

namespace riftlab::app {

using config_detail::unitSuffix;

std::string formatConfigTable(const AppConfig& config, bool markdown) {
    const AppConfig defaults;
    std::ostringstream os;
    if (markdown) {
        os << "| Key | Value | Default | Unit | Allowed | Description |\n|---|---|---|---|---|---|\n";
        for (const ParamDescriptor& d : paramDescriptors()) {
            os << "| `" << d.key << "` | " << formatValue(d.get(config)) << " | " << formatValue(d.get(defaults))
               << " | " << (d.unit.empty() ? "-" : d.unit) << " | " << rangeText(d) << " | " << d.description << " |\n";
        }
        return os.str();
    }
    std::size_t wk = 3, wv = 5;
    for (const ParamDescriptor& d : paramDescriptors()) {
        wk = std::max(wk, d.key.size());
        wv = std::max(wv, formatValue(d.get(config)).size() + d.unit.size() + 1);
    }
    for (const ParamDescriptor& d : paramDescriptors()) {
        const ParamValue cur = d.get(config);
        const bool changed = formatValue(cur) != formatValue(d.get(defaults));
        os << std::left << std::setw(static_cast<int>(wk) + 2) << d.key << std::setw(static_cast<int>(wv) + 2)
           << (formatValue(cur) + unitSuffix(d)) << d.description << " [" << rangeText(d);
        if (changed) os << "; default " << formatValue(d.get(defaults));
        os << "]\n";
    }
    return os.str();
}

}  // namespace riftlab::app
