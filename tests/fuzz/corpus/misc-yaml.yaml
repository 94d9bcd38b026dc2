%YAML 1.2
%TAG ! tag:example.com,2000:
--- !map
name: !!str 123
seed: !int 5
controller: {poles: !seq [-2, -3], feedforward: !!bool "true"}
plant: {method: !!str bdf}
? [complex, key]
: value
"quoted\u0000key": |
  block
  text
... 
