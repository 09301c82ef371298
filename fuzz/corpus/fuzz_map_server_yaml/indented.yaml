image: map.pgm
  resolution: 0.05
