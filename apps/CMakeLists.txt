# apps are added as they land
