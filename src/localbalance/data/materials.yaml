# Table 1 of the supplemental ("List of materials composing the scenes in Figure 1"),
# in the table's order.  Lambert: RGB albedo rho.  GGX: roughness (Mitsuba's alpha) and
# the RGB complex refractive index n = eta + i*k of the Fresnel term.  Names are the
# table's comments (null where it gives none; 10 and 11 are custom-made).
# The scenes' BSDFs are generated from this file (scenes/generate.py); edit it, then rerun.
materials:
  - {id: "1", type: lambert, name: null, albedo: [0.68, 0.71, 0.725]}
  - {id: "2", type: lambert, name: null, albedo: [0.63, 0.065, 0.05]}
  - {id: "3", type: lambert, name: null, albedo: [0.14, 0.45, 0.091]}
  - {id: "4.a", type: ggx, name: aluminium, roughness: 0.1,
     eta: [1.5580, 1.0152, 0.63324], k: [7.7124, 6.6273, 5.4544]}
  - {id: "4.b", type: ggx, name: aluminium, roughness: 0.001,
     eta: [1.5580, 1.0152, 0.63324], k: [7.7124, 6.6273, 5.4544]}
  - {id: "4.c", type: ggx, name: aluminium, roughness: 0.2,
     eta: [1.5580, 1.0152, 0.63324], k: [7.7124, 6.6273, 5.4544]}
  - {id: "5", type: ggx, name: copper, roughness: 0.2,
     eta: [0.27527, 0.91110, 1.2404], k: [3.3726, 2.6202, 2.3929]}
  - {id: "6", type: lambert, name: null, albedo: [0.8, 0.8, 0.8]}
  - {id: "7", type: ggx, name: gold, roughness: 0.05,
     eta: [0.11114, 0.29172, 1.4733], k: [1.7702, 2.3914, 3.5041]}
  - {id: "8", type: ggx, name: titanium carbide, roughness: 0.1,
     eta: [3.1170, 2.9936, 2.8555], k: [2.7282, 2.5065, 2.4078]}
  - {id: "9", type: lambert, name: null, albedo: [0.481, 0.457, 0.8]}
  - {id: "10", type: ggx, name: custom, roughness: 0.9,
     eta: [3.6777, 3.3376, 2.5480], k: [7.1884, 4.0247, 1.3820]}
  - {id: "11", type: ggx, name: custom, roughness: 0.65,
     eta: [3.0272, 2.0552, 1.5506], k: [2.6332, 0.62672, 0.17958]}
