- {name: r0, speed: 0.8, width: 0.5, type: thorvald, attributes: [picker, small], start: a}
- name: r1
  speed: 1.2
- {name: "r\u00e92", type: default}
