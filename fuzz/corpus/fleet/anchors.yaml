robots:
- &r {name: x, speed: 0.5}
- {<<: *r, name: y}
