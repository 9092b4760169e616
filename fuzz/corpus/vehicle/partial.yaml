name: tiny
mass_kg: {value: 1.0, unit: kg, provenance: "x"}
