// The option table shared by ftncfm_train and train_node.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "ftncfm_models/training_options.h"

namespace ftncfm::models {
namespace {

TEST(TrainingOptions, EveryNameSetsItsField) {
  TrainingRunOptions o;
  setTrainingOption(o, "lr", "0.001");
  setTrainingOption(o, "batch", "32");
  setTrainingOption(o, "max_steps", "700");
  setTrainingOption(o, "seed", "18446744073709551615");
  setTrainingOption(o, "cnn_channels", "8,16");
  setTrainingOption(o, "coordinate_channels", "false");
  setTrainingOption(o, "image_size", "24");
  setTrainingOption(o, "max_tokens", "5");
  EXPECT_EQ(o.config.learning_rate, 0.001);
  EXPECT_EQ(o.config.batch_size, 32);
  EXPECT_EQ(o.config.max_steps, 700);
  EXPECT_EQ(o.config.seed, 18446744073709551615ull);
  EXPECT_EQ(o.config.model.cnn_channels, (std::vector<int>{8, 16}));
  EXPECT_FALSE(o.config.model.coordinate_channels);
  EXPECT_EQ(o.config.model.image_width, 24);
  EXPECT_EQ(o.config.model.image_height, 24);
  EXPECT_EQ(o.config.model.max_instruction_tokens, 5);
  // Every listed name is accepted (with a value of its kind).
  for (const std::string& name : trainingOptionNames()) {
    TrainingRunOptions scratch;
    const std::string value = name == "image_encoder"         ? "cnn_patches"
                              : name == "coordinate_channels" ? "true"
                              : name.find("cnn_") == 0        ? "2,2"
                                                              : "1";
    EXPECT_NO_THROW(setTrainingOption(scratch, name, value)) << name;
  }
}

TEST(TrainingOptions, BadInputNamesTheOption) {
  TrainingRunOptions o;
  try {
    setTrainingOption(o, "batch", "many");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("batch"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("many"), std::string::npos) << error.what();
  }
  EXPECT_THROW(setTrainingOption(o, "no_such_option", "1"), std::invalid_argument);
  EXPECT_THROW(setTrainingOption(o, "coordinate_channels", "maybe"), std::invalid_argument);
  setTrainingOption(o, "patience", "0");
  EXPECT_THROW(o.resolved(), std::invalid_argument);  // validate() runs
}

// Issue 15: the whole text is the value (std::stoll read "12abc" as 12 and "5.5" as 5), finite
// ("inf" trained to NaN and wrote the checkpoint), a seed is not negative ("-1" became 2^64 - 1),
// an int fits; the architecture is checked by resolved(), before any data is loaded.
TEST(TrainingOptions, ValuesAreWholeFiniteAndInRange) {
  const std::pair<const char*, const char*> bad[] = {{"lr", "nan"},
                                                     {"lr", "inf"},
                                                     {"weight_decay", "-nan"},
                                                     {"max_steps", "12abc"},
                                                     {"max_steps", "5.5"},
                                                     {"seed", "-1"},
                                                     {"batch", "99999999999"},
                                                     {"dropout", "nan"},
                                                     {"cnn_channels", "8,x"},
                                                     {"guide_fraction", "nan"},
                                                     {"threads", ""}};
  for (const auto& [name, value] : bad) {
    TrainingRunOptions o;
    try {
      setTrainingOption(o, name, value);
      ADD_FAILURE() << name << " " << value << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what())
                    .find(std::string("training option ") + name + ": bad value '" + value + "'"),
                std::string::npos)
          << error.what();
    }
  }
  TrainingRunOptions o;
  setTrainingOption(o, "image_encoder", "bogus");
  EXPECT_THROW(o.resolved(), std::invalid_argument);
}

TEST(TrainingOptions, GuideOfSetsTheBudget) {
  TrainingRunOptions o;
  setTrainingOption(o, "guide_of", "3000");
  EXPECT_EQ(o.resolved().budget_steps, 300);  // default fraction 0.10
  setTrainingOption(o, "guide_fraction", "0.15");
  EXPECT_EQ(o.resolved().budget_steps, 450);
  setTrainingOption(o, "guide_of", "0");
  setTrainingOption(o, "budget_steps", "12");
  EXPECT_EQ(o.resolved().budget_steps, 12);
}

}  // namespace
}  // namespace ftncfm::models
