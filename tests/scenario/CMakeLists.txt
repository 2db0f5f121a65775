hug_test(test_scenario)
