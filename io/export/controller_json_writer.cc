#include "io/export/controller_json_writer.h"

#include <sstream>

#include "io/export/export_text.h"

namespace usvtune {
namespace {

std::string Str(std::string_view s) {
  // Names and paths: JSON-escape quotes, backslashes and control bytes.
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Vec(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + ShortestText(v[i]);
  return s + "]";
}

const char* Bool(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string ControllerJsonText(const runtime::AdrcParams<double>& p, const ExportInfo& info) {
  std::ostringstream o;
  o << "{\n  \"kind\": \"" << kControllerFileKind
    << "\",\n  \"version\": " << kControllerFileVersion << ",\n  \"source\": " << Str(info.source)
    << ",\n  \"variant\": " << Str(info.variant) << ",\n  \"Ts\": " << ShortestText(p.Ts)
    << ",\n  \"mapping\": \"" << MappingName(p.mapping) << "\",\n  \"channels\": [";
  for (int c = 0; c < runtime::kChannels; ++c) {
    const runtime::ChannelParams<double>& ch = p.channel[c];
    const runtime::ObserverParams<double>& ob = ch.observer;
    o << (c ? ",\n" : "\n") << "    {\n      \"name\": \"" << kExportChannelNames[c]
      << "\",\n      \"observer\": {\n        \"form\": \"" << FormName(ob.form)
      << "\",\n        \"n\": " << ob.n << ",\n        \"Ad\": [";
    for (int i = 0; i < ob.n; ++i) o << (i ? ",\n" : "\n") << "          " << Vec(ob.Ad[i], ob.n);
    o << "\n        ],\n        \"Bd\": " << Vec(ob.Bd, ob.n)
      << ",\n        \"L\": " << Vec(ob.L, ob.n)
      << ",\n        \"output_index\": " << ob.output_index
      << ",\n        \"p_index\": " << ob.p_index << ",\n        \"v_index\": " << ob.v_index
      << ",\n        \"f_index\": " << ob.f_index
      << ",\n        \"integral\": " << Bool(ob.integral)
      << "\n      },\n      \"kp\": " << ShortestText(ch.kp)
      << ",\n      \"kd\": " << ShortestText(ch.kd) << ",\n      \"b0\": " << ShortestText(ch.b0)
      << ",\n      \"feedforward\": " << Bool(ch.feedforward)
      << ",\n      \"mass\": " << ShortestText(ch.mass)
      << ",\n      \"saturate\": " << Bool(ch.saturate)
      << ",\n      \"tau_max\": " << ShortestText(ch.tau_max)
      << ",\n      \"rate_limit\": " << Bool(ch.rate_limit)
      << ",\n      \"tau_rate_max\": " << ShortestText(ch.tau_rate_max) << "\n    }";
  }
  o << "\n  ]";
  if (info.hull) {
    const HullParamsT<double>& h = info.hull->hull;
    double v[9];
    VrxValues(ToVrx(*info.hull), v);
    o << ",\n  \"hull\": {\n    \"source\": " << Str(info.hull_source)
      << ",\n    \"rigid_mass\": " << ShortestText(info.hull->rigid_mass)
      << ",\n    \"rigid_inertia\": " << ShortestText(info.hull->rigid_inertia)
      << ",\n    \"vrx\": {";
    for (int i = 0; i < 9; ++i)
      o << (i ? ", " : "") << "\"" << kVrxNames[i] << "\": " << ShortestText(v[i]);
    const double M[3] = {h.m11, h.m22, h.m33}, Dl[3] = {h.Xu, h.Yv, h.Nr},
                 Dq[3] = {h.Xuu, h.Yvv, h.Nrr};
    o << "},\n    \"fossen\": {\"M\": " << Vec(M, 3) << ", \"D_linear\": " << Vec(Dl, 3)
      << ", \"D_quadratic\": " << Vec(Dq, 3) << "}\n  }";
  }
  o << "\n}\n";
  return o.str();
}

}  // namespace usvtune
