// Helpers shared by the config's parts (config_table, config_validate, config_codec, config_printer); not for the
// config's users, who include app/config/config.hpp.
#pragma once

#include <string>
#include <string_view>

#include "app/config/config.hpp"

namespace riftlab::app::config_detail {

// A number as the table and the messages show it: integers without a fraction, else 10 significant digits.
std::string numberText(double x);
// "true or false", "an integer", "a number", ...: what a value of the type must be, for messages.
std::string typeName(ParamType t);
// " UNIT", or "" for a unitless parameter.
std::string unitSuffix(const ParamDescriptor& d);
// " (did you mean 'KEY'?)" for the closest key when it is close enough, else "".
std::string suggestion(std::string_view key);

}  // namespace riftlab::app::config_detail
