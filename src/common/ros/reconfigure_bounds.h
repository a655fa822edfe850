// Start-up parameters outside a dynamic_reconfigure range: the server clamps them silently;
// this says so. Call before creating the Server:
//   for (const auto& w : sigma::outOfRangeParams<MyConfig>(pnh)) NODELET_WARN("%s", w.c_str());
// Each message names the parameter, the value, the range and the value used.
#pragma once
#include <string>
#include <vector>

#include <boost/any.hpp>
#include <ros/node_handle.h>

namespace sigma {

template <class ConfigT>
std::vector<std::string> outOfRangeParams(const ros::NodeHandle& pnh) {
  std::vector<std::string> out;
  const ConfigT& lo = ConfigT::__getMin__();
  const ConfigT& hi = ConfigT::__getMax__();
  for (const auto& d : ConfigT::__getParamDescriptions__()) {
    if (d->type != "int" && d->type != "double") continue;
    XmlRpc::XmlRpcValue x;
    if (!pnh.getParam(d->name, x)) continue;
    double v;
    if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v = static_cast<int>(x);
    else if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v = static_cast<double>(x);
    else continue;
    boost::any a, b;
    d->getValue(lo, a);
    d->getValue(hi, b);
    const double mn = d->type == "int" ? boost::any_cast<int>(a) : boost::any_cast<double>(a);
    const double mx = d->type == "int" ? boost::any_cast<int>(b) : boost::any_cast<double>(b);
    if (v >= mn && v <= mx) continue;
    out.push_back("~" + d->name + " = " + std::to_string(v) + " is outside its range [" +
                  std::to_string(mn) + ", " + std::to_string(mx) + "] (cfg); clamped to " +
                  std::to_string(v < mn ? mn : mx));
  }
  return out;
}

}  // namespace sigma
