//! Thermal materials: the presets carry PHYSICS.md §3's values, the enthalpy law inverts,
//! and non-physical properties are typed errors.

use approx::assert_relative_eq;
use floe_heat::material::{ICE_DENSITY, ICE_LATENT_HEAT, WATER_DENSITY};
use floe_heat::{Error, MeltingSolid, SinglePhase, ThermalMaterial};
use proptest::prelude::*;

#[test]
fn presets_carry_the_table_values() {
    let ice = MeltingSolid::ice();
    assert_eq!(ice.solid(), (2050.0, 2.22));
    assert_eq!(ice.liquid(), (4182.0, 0.598));
    assert_eq!(ice.latent_heat(), 3.34e5);
    assert_eq!(ice.melting_point(), 0.0);
    assert_eq!((ICE_DENSITY, WATER_DENSITY), (917.0, 1000.0));
    let water = SinglePhase::water();
    assert_eq!(water.heat_capacity(0.0), 4182.0);
    assert_eq!(water.conductivity(0.0), 0.598);
    assert!(ice.melts() && !water.melts());
}

#[test]
fn melt_water_and_water_share_one_enthalpy_reference() {
    let (ice, water) = (MeltingSolid::ice(), SinglePhase::water());
    for t in [0.5, 5.0, 20.0] {
        assert_relative_eq!(
            ice.enthalpy(t, 1.0),
            water.enthalpy(t, 1.0),
            max_relative = 1e-15
        );
    }
    assert_eq!(water.enthalpy(0.0, 1.0), ICE_LATENT_HEAT);
}

#[test]
fn ice_phases_follow_the_enthalpy_method() {
    let ice = MeltingSolid::ice();
    let l = ice.latent_heat();
    // Solid, mushy, liquid.
    assert_relative_eq!(ice.temperature(-4100.0), -2.0, max_relative = 1e-15);
    assert_eq!(ice.liquid_fraction(-4100.0), 0.0);
    assert_eq!(ice.temperature(0.25 * l), 0.0);
    assert_eq!(ice.liquid_fraction(0.25 * l), 0.25);
    assert!(ice.heat_capacity(0.25 * l).is_infinite());
    assert_relative_eq!(ice.conductivity(0.25 * l), 0.75 * 2.22 + 0.25 * 0.598);
    assert_relative_eq!(ice.temperature(l + 4182.0), 1.0, max_relative = 1e-15);
    assert_eq!(ice.liquid_fraction(l + 1.0), 1.0);
    assert_eq!(
        (ice.min_heat_capacity(), ice.max_conductivity()),
        (2050.0, 2.22)
    );
}

#[test]
fn non_physical_properties_are_errors() {
    let err = MeltingSolid::new("x", (2050.0, -1.0), (4182.0, 0.6), 0.0, 3e5).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidMaterial {
            property: "solid conductivity",
            value: -1.0,
            ..
        }
    ));
    assert_eq!(
        err.to_string(),
        "material `x`: solid conductivity = -1 is invalid: it must be finite and >= 0"
    );
    assert!(matches!(
        MeltingSolid::new("x", (2050.0, 2.2), (0.0, 0.6), 0.0, 3e5),
        Err(Error::InvalidMaterial {
            property: "liquid heat capacity",
            ..
        })
    ));
    assert!(matches!(
        MeltingSolid::new("x", (2050.0, 2.2), (4182.0, 0.6), 0.0, -1.0),
        Err(Error::InvalidMaterial {
            property: "latent heat",
            value: -1.0,
            ..
        })
    ));
    assert!(matches!(
        MeltingSolid::new("x", (2050.0, 2.2), (4182.0, 0.6), f64::NAN, 1.0),
        Err(Error::InvalidMaterial {
            property: "melting point",
            ..
        })
    ));
    assert!(matches!(
        SinglePhase::new("y", -5.0, 1.0, 0.0, 0.0, true),
        Err(Error::InvalidMaterial {
            property: "heat capacity",
            value: -5.0,
            ..
        })
    ));
    assert!(matches!(
        SinglePhase::new("y", 5.0, f64::INFINITY, 0.0, 0.0, true),
        Err(Error::InvalidMaterial {
            property: "conductivity",
            ..
        })
    ));
    // L = 0 and k = 0 are physical (no latent heat, an insulator).
    assert!(MeltingSolid::new("z", (1.0, 0.0), (1.0, 0.0), 0.0, 0.0).is_ok());
}

proptest! {
    #[test]
    fn ice_temperature_and_fraction_round_trip(t in -50.0f64..50.0, phi in 0.0f64..=1.0) {
        let ice = MeltingSolid::ice();
        let t = if t.abs() < 1e-3 { 0.0 } else { t };
        let e = ice.enthalpy(t, phi);
        prop_assert!((ice.temperature(e) - t).abs() <= 1e-12 * (1.0 + t.abs()));
        let expected_phi = if t < 0.0 { 0.0 } else if t > 0.0 { 1.0 } else { phi };
        prop_assert!((ice.liquid_fraction(e) - expected_phi).abs() <= 1e-12);
        // And back: e from (T, φ) of e.
        let e2 = ice.enthalpy(ice.temperature(e), ice.liquid_fraction(e));
        prop_assert!((e2 - e).abs() <= 1e-9 * (1.0 + e.abs()));
    }

    #[test]
    fn water_round_trip(t in -20.0f64..100.0) {
        let water = SinglePhase::water();
        prop_assert!((water.temperature(water.enthalpy(t, 1.0)) - t).abs() <= 1e-11);
    }

    #[test]
    fn ice_temperature_is_monotone_and_continuous(e in -2e5f64..8e5, de in 0.0f64..1e4) {
        let ice = MeltingSolid::ice();
        let (t0, t1) = (ice.temperature(e), ice.temperature(e + de));
        prop_assert!(t1 >= t0);
        // Lipschitz with the smallest heat capacity: no jumps.
        prop_assert!(t1 - t0 <= de / 2050.0 * (1.0 + 1e-12) + 1e-12);
    }
}
