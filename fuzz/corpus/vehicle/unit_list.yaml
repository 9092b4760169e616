mass_kg: {value: 1, unit: [kg]}
