format: 1
id: "x\ntouch INJECTED #"
seed: 1
scenarios: [@SRC@/tests/set/short.yaml]
