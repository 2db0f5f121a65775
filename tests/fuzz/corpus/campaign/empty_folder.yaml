format: 1
id: empty-folder
seed: 1
scenarios: [@SRC@/fixtures]
