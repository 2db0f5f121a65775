format: 1
id: folder
seed: 1
tags: [water]
scenarios: [@SRC@/fixtures/scenarios]
