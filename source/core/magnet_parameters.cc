// The Magnets section: its entries, and the magnets of a scene from them
// (the other sections in parameters.cc).

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/utilities.h>

#include <cmath>

#include "parameter_bounds.h"

namespace ferroslosh
{
  void
  MagnetParameters::declare_parameters(ParameterHandler &prm)
  {
    const MagnetParameters defaults;
    prm.enter_subsection("Magnets");
    prm.declare_entry(
      "Arrangement",
      option_name(defaults.arrangement),
      option_pattern<Arrangement>(),
      "beside tank: Configs. 1-2 of Fig. 2.1b (one magnet left, one right of "
      "the tank); above and below tank: Configs. 3-4; explicit: the lists "
      "<Centres>, <Sizes>, <Remanent flux densities>; none.");
    prm.declare_entry("Distance to tank",
                      number_to_string(defaults.distance_to_tank),
                      Patterns::Double(minimum_length, maximum_length),
                      "beside tank, above and below tank: distance d_m from "
                      "the tank's inner wall to the nearest magnet face (m), "
                      "in [1e-4, 1e3] and larger than <Geometry/Coil gap> "
                      "(Sec. 2.1: 0.04).");
    prm.declare_entry("Height above surface",
                      number_to_string(defaults.height_above_surface),
                      Patterns::Double(-maximum_length, maximum_length),
                      "beside tank: height h_m of the magnet centres above the "
                      "initial free surface (m), in [-1e3, 1e3]; negative "
                      "places them below it (Sec. 2.1: 0.025). With "
                      "<Height reference> = tank floor, the height above the "
                      "tank floor.");
    prm.declare_entry("Height reference",
                      option_name(defaults.height_reference),
                      option_pattern<HeightReference>(),
                      "beside tank: what <Height above surface> is measured "
                      "from. initial surface: the flat fluid's surface (h_m "
                      "of Sec. 3.1.1.2; the magnets move with <Geometry/Fill "
                      "depth>); tank floor: the magnets stay put when the "
                      "fill depth changes (the fill-level study of Sec. "
                      "3.1.2.2 with the magnets of Fig. 3.8 at the tank's "
                      "top edge).");
    prm.declare_entry("Size",
                      "0.0127, 0.0245, 0.3048",
                      Patterns::List(Patterns::Double(minimum_length,
                                                      maximum_length),
                                     3,
                                     3,
                                     ","),
                      "Extents of each magnet (m): normal to the face that "
                      "looks at the tank, along that face in the sloshing "
                      "plane, and along z (Sec. 2.1: 30.48 x 2.45 x 1.27 cm "
                      "bars; doc/magnets.md explains the default), each in "
                      "[1e-4, 1e3].");
    prm.declare_entry("Magnetization",
                      option_name(defaults.magnetization),
                      option_pattern<Magnetization>(),
                      "Direction of the remanent flux density: normal to the "
                      "tank-facing face (poles on the large faces) or along "
                      "it.");
    prm.declare_entry("Poles",
                      option_name(defaults.poles),
                      option_pattern<Poles>(),
                      "aligned: both magnetized the same way (Configs. 1, 3); "
                      "facing: north poles towards each other (Configs. 2, 4; "
                      "Sec. 2.3.1.1); away: south poles towards each other. "
                      "With <Magnetization = along face>, facing means the "
                      "first (left/bottom) magnet along +x/+y and the second "
                      "opposite.");
    prm.declare_entry("Remanence",
                      number_to_string(defaults.remanence),
                      Patterns::Double(1e-3, 10),
                      "beside tank, above and below tank: magnitude of the "
                      "remanent flux density B0 (T), in [1e-3, 10] (ferrite: "
                      "0.38, NdFeB: about 1.2).");
    prm.declare_entry("Centres",
                      defaults.centres,
                      Patterns::Anything(),
                      "explicit: magnet centres (m), 'x, y[, z]; x, y[, z]; "
                      "...'.");
    prm.declare_entry("Sizes",
                      defaults.sizes,
                      Patterns::Anything(),
                      "explicit: magnet extents along x, y[, z] (m), one item "
                      "per magnet, each > 0.");
    prm.declare_entry(
      "Remanent flux densities",
      defaults.remanences,
      Patterns::Anything(),
      "explicit: remanent flux density vectors B0 (T), one item "
      "per magnet.");
    prm.leave_subsection();
  }



  void
  MagnetParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Magnets");
    arrangement      = get_option<Arrangement>(prm, "Magnets", "Arrangement");
    distance_to_tank = prm.get_double("Distance to tank");
    height_above_surface = prm.get_double("Height above surface");
    height_reference =
      get_option<HeightReference>(prm, "Magnets", "Height reference");
    const auto s = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Size")));
    for (unsigned int d = 0; d < 3; ++d)
      size[d] = s[d];
    magnetization = get_option<Magnetization>(prm, "Magnets", "Magnetization");
    poles         = get_option<Poles>(prm, "Magnets", "Poles");
    remanence     = prm.get_double("Remanence");
    centres       = prm.get("Centres");
    sizes         = prm.get("Sizes");
    remanences    = prm.get("Remanent flux densities");
    prm.leave_subsection();
  }



  namespace
  {
    /** Open boxes overlap (touching faces do not count). */
    bool
    boxes_overlap(const std::array<double, 3> &c1,
                  const std::array<double, 3> &s1,
                  const std::array<double, 3> &c2,
                  const std::array<double, 3> &s2,
                  const unsigned int           n_dims)
    {
      const double tolerance = 1e-12;
      for (unsigned int d = 0; d < n_dims; ++d)
        if (std::abs(c1[d] - c2[d]) >= 0.5 * (s1[d] + s2[d]) - tolerance)
          return false;
      return true;
    }
  } // namespace



  std::vector<MagnetParameters::Magnet>
  MagnetParameters::make_magnets(const GeometryParameters &geometry) const
  {
    std::vector<Magnet> magnets;
    const double        L = geometry.tank_length, H = geometry.tank_height;

    if (arrangement == Arrangement::explicit_)
      {
        const auto c = parse_point_list(centres, "Magnets/Centres");
        const auto s = parse_point_list(sizes, "Magnets/Sizes");
        const auto b =
          parse_point_list(remanences, "Magnets/Remanent flux densities");
        if (c.size() != s.size() || c.size() != b.size())
          throw InputError(
            "The entries <Magnets/Centres>, <Magnets/Sizes> and "
            "<Magnets/Remanent flux densities> must list the same number of "
            "magnets, but list " +
            std::to_string(c.size()) + ", " + std::to_string(s.size()) +
            " and " + std::to_string(b.size()) + ".");
        for (unsigned int m = 0; m < c.size(); ++m)
          {
            Magnet magnet{c[m], s[m], b[m]};
            if (magnet.size[2] == 0)
              magnet.size[2] = size[2];
            for (unsigned int d = 0; d < 3; ++d)
              if (!(magnet.size[d] > 0))
                throw_out_of_range("Magnets/Sizes",
                                   sizes,
                                   "(0, inf) m for every extent");
            magnets.push_back(magnet);
          }
      }
    else if (arrangement == Arrangement::beside_tank ||
             arrangement == Arrangement::above_and_below_tank)
      {
        const bool         beside = (arrangement == Arrangement::beside_tank);
        const unsigned int normal = beside ? 0 : 1; // axis towards the tank
        const unsigned int along  = beside ? 1 : 0;
        const unsigned int axis =
          (magnetization == Magnetization::normal_to_face) ? normal : along;

        std::array<double, 3> extent;
        extent[normal] = size[0];
        extent[along]  = size[1];
        extent[2]      = size[2];

        const double half_tank = 0.5 * (beside ? L : H);
        const double offset    = half_tank + distance_to_tank + 0.5 * size[0];
        const double along_position =
          beside ? -0.5 * H +
                     (height_reference == HeightReference::initial_surface ?
                        geometry.fill_depth :
                        0.) +
                     height_above_surface :
                   0.;

        for (const int side : {-1, +1})
          {
            Magnet magnet;
            magnet.centre                = {{0., 0., 0.}};
            magnet.centre[normal]        = side * offset;
            magnet.centre[along]         = along_position;
            magnet.size                  = extent;
            magnet.remanent_flux_density = {{0., 0., 0.}};
            double sign                  = +1;
            if (poles == Poles::facing)
              sign = (side < 0 ? +1 : -1);
            else if (poles == Poles::away)
              sign = (side < 0 ? -1 : +1);
            magnet.remanent_flux_density[axis] = sign * remanence;
            magnets.push_back(magnet);
          }
      }

    // The coil region: nothing magnetic may sit inside the winding.
    const std::array<double, 3> coil_centre = {{0., 0., 0.}};
    const std::array<double, 3> coil_size   = {
        {L + 2 * geometry.coil_gap,
         H + 2 * geometry.coil_gap,
         geometry.tank_width + 2 * geometry.coil_gap}};
    const unsigned int n_dims = 2; // overlap in the sloshing plane
    for (unsigned int m = 0; m < magnets.size(); ++m)
      {
        const auto &a = magnets[m];
        if (boxes_overlap(a.centre, a.size, coil_centre, coil_size, n_dims))
          throw InputError(
            "Magnet " + std::to_string(m + 1) + " (centre " +
            number_to_string(a.centre[0]) + ", " +
            number_to_string(a.centre[1]) + " m, size " +
            number_to_string(a.size[0]) + " x " + number_to_string(a.size[1]) +
            " m) overlaps the tank or the coil around it (the tank grown by "
            "<Geometry/Coil gap>); move it out (<Magnets/Distance to tank> "
            "must exceed <Geometry/Coil gap>, explicit centres must keep the "
            "magnet outside |x| < " +
            number_to_string(0.5 * coil_size[0]) + ", |y| < " +
            number_to_string(0.5 * coil_size[1]) + " m).");
        for (unsigned int n = 0; n < m; ++n)
          if (boxes_overlap(a.centre,
                            a.size,
                            magnets[n].centre,
                            magnets[n].size,
                            n_dims))
            throw InputError("Magnets " + std::to_string(n + 1) + " and " +
                             std::to_string(m + 1) +
                             " overlap; the entries of <Magnets> must place "
                             "them apart.");
      }
    return magnets;
  }



  // ---------------------------------------------------------------- Materials
} // namespace ferroslosh
