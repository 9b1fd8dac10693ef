# a list, not a scenario map
- name: a
- name: b
