# expect: 2:1 missing field `plant`
