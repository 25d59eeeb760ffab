// The compiled anchor of the bench: OCC's own C++ evaluators timed on the parameters our code evaluates.
//
//   occ_anchor curve|surface DEFINITION PARAMS OUT REPEATS
//
// DEFINITION (text, whitespace separated):
//   curve:   degree npoles dim rational nknots  knots... mults...  poles (npoles x dim)  [weights (npoles)]
//   surface: udeg vdeg nu nv rational nuk nvk  uknots... umults... vknots... vmults...
//            poles (nu x nv x 3, u-major)  [weights (nu x nv)]
// PARAMS: raw little-endian float64; curve: t0 t1 ...; surface: u0 v0 u1 v1 ...
// OUT:    raw float64, the D0 points (n x 3) of the last D0 pass, so that the caller can check that both sides
//         evaluated the same thing.
// Prints one line of JSON: the median wall time of one pass over all parameters for D0 and for D1.
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

static std::vector<double> read_params(const char *path) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  std::streamoff bytes = in.tellg();
  in.seekg(0);
  std::vector<double> v(static_cast<size_t>(bytes) / sizeof(double));
  in.read(reinterpret_cast<char *>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  return v;
}

template <class F> static double median_seconds(int repeats, F pass) {
  std::vector<double> samples;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    pass();
    auto t1 = std::chrono::steady_clock::now();
    samples.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(samples.begin(), samples.end());
  return samples[samples.size() / 2];
}

static void read_knots(std::istream &in, int n, TColStd_Array1OfReal &knots, TColStd_Array1OfInteger &mults) {
  for (int i = 1; i <= n; ++i) in >> knots(i);
  for (int i = 1; i <= n; ++i) in >> mults(i);
}

static int run_curve(std::istream &def, const std::vector<double> &t, const char *out, int repeats) {
  int degree, npoles, dim, rational, nk;
  def >> degree >> npoles >> dim >> rational >> nk;
  TColStd_Array1OfReal knots(1, nk);
  TColStd_Array1OfInteger mults(1, nk);
  read_knots(def, nk, knots, mults);
  TColgp_Array1OfPnt poles(1, npoles);
  for (int i = 1; i <= npoles; ++i) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < dim; ++k) def >> c[k];
    poles(i) = gp_Pnt(c[0], c[1], c[2]);
  }
  Handle(Geom_BSplineCurve) curve;
  if (rational) {
    TColStd_Array1OfReal w(1, npoles);
    for (int i = 1; i <= npoles; ++i) def >> w(i);
    curve = new Geom_BSplineCurve(poles, w, knots, mults, degree);
  } else {
    curve = new Geom_BSplineCurve(poles, knots, mults, degree);
  }
  const size_t n = t.size();
  std::vector<double> pts(3 * n);
  double sink = 0;
  double d0 = median_seconds(repeats, [&] {
    gp_Pnt p;
    for (size_t i = 0; i < n; ++i) {
      curve->D0(t[i], p);
      pts[3 * i] = p.X(); pts[3 * i + 1] = p.Y(); pts[3 * i + 2] = p.Z();
    }
  });
  double d1 = median_seconds(repeats, [&] {
    gp_Pnt p; gp_Vec v;
    for (size_t i = 0; i < n; ++i) {
      curve->D1(t[i], p, v);
      sink += v.X();
    }
  });
  std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char *>(pts.data()),
                                             static_cast<std::streamsize>(pts.size() * sizeof(double)));
  std::printf("{\"points\": %zu, \"d0_seconds\": %.9g, \"d1_seconds\": %.9g, \"sink\": %.3g}\n", n, d0, d1, sink);
  return 0;
}

static int run_surface(std::istream &def, const std::vector<double> &uv, const char *out, int repeats) {
  int udeg, vdeg, nu, nv, rational, nuk, nvk;
  def >> udeg >> vdeg >> nu >> nv >> rational >> nuk >> nvk;
  TColStd_Array1OfReal uk(1, nuk), vk(1, nvk);
  TColStd_Array1OfInteger um(1, nuk), vm(1, nvk);
  read_knots(def, nuk, uk, um);
  read_knots(def, nvk, vk, vm);
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j) {
      double x, y, z;
      def >> x >> y >> z;
      poles(i, j) = gp_Pnt(x, y, z);
    }
  Handle(Geom_BSplineSurface) surf;
  if (rational) {
    TColStd_Array2OfReal w(1, nu, 1, nv);
    for (int i = 1; i <= nu; ++i)
      for (int j = 1; j <= nv; ++j) def >> w(i, j);
    surf = new Geom_BSplineSurface(poles, w, uk, vk, um, vm, udeg, vdeg);
  } else {
    surf = new Geom_BSplineSurface(poles, uk, vk, um, vm, udeg, vdeg);
  }
  const size_t n = uv.size() / 2;
  std::vector<double> pts(3 * n);
  double sink = 0;
  double d0 = median_seconds(repeats, [&] {
    gp_Pnt p;
    for (size_t i = 0; i < n; ++i) {
      surf->D0(uv[2 * i], uv[2 * i + 1], p);
      pts[3 * i] = p.X(); pts[3 * i + 1] = p.Y(); pts[3 * i + 2] = p.Z();
    }
  });
  double d1 = median_seconds(repeats, [&] {
    gp_Pnt p; gp_Vec du, dv;
    for (size_t i = 0; i < n; ++i) {
      surf->D1(uv[2 * i], uv[2 * i + 1], p, du, dv);
      sink += du.X() + dv.Y();
    }
  });
  std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char *>(pts.data()),
                                             static_cast<std::streamsize>(pts.size() * sizeof(double)));
  std::printf("{\"points\": %zu, \"d0_seconds\": %.9g, \"d1_seconds\": %.9g, \"sink\": %.3g}\n", n, d0, d1, sink);
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: occ_anchor curve|surface DEFINITION PARAMS OUT REPEATS\n");
    return 2;
  }
  std::ifstream def(argv[2]);
  if (!def) {
    std::fprintf(stderr, "occ_anchor: cannot read %s\n", argv[2]);
    return 2;
  }
  std::vector<double> params = read_params(argv[3]);
  int repeats = std::max(1, std::atoi(argv[5]));
  try {
    std::string kind = argv[1];
    if (kind == "curve") return run_curve(def, params, argv[4], repeats);
    if (kind == "surface") return run_surface(def, params, argv[4], repeats);
  } catch (const Standard_Failure &e) {
    std::fprintf(stderr, "occ_anchor: OCC raised %s\n", e.GetMessageString());
    return 3;
  }
  std::fprintf(stderr, "occ_anchor: unknown kind %s\n", argv[1]);
  return 2;
}
