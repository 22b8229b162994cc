from nudge_dsl.cli.app import main

main()
